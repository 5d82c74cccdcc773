// The specimen file (HDF5): a consolidated specimen — every body (shape, position, orientation,
// mass properties, volume), its member spheres, the walls, the material, the stress state,
// void ratio and coordination number. Layout: docs/direct-shear.md, "Specimen file".
// Written under a temporary name and renamed when complete, like run files.
#pragma once

#include <string>

#include "engine/core/status.h"
#include "engine/scenes/specimen.h"

namespace graindem {

inline constexpr const char* kSpecimenFileFormat = "graindem.specimen";
inline constexpr std::int64_t kSpecimenFileVersion = 1;

Status WriteSpecimenFile(const std::string& path, const Specimen& specimen);
StatusOr<Specimen> ReadSpecimenFile(const std::string& path);

}  // namespace graindem
