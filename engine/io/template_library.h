// Template library file (HDF5): a set of shape templates, each with its source, SH
// coefficients, generation parameters, member spheres, mass properties of particle and clump,
// deviations and descriptors. Layout: docs/template-library.md.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/shape/shape_template.h"

namespace graindem {

inline constexpr const char* kTemplateLibraryFormat = "graindem.template_library";
// Version 2 added the filling method (optimized | paper) with its parameters and the fidelity
// group (IoU, surface distances, smallest member); version 1 files are still read (method
// paper, fidelity not measured except the smallest member, which follows from the spheres).
inline constexpr std::int64_t kTemplateLibraryVersion = 2;

// Writes (truncating) `path`. Template names must be unique and non-empty and contain no '/'.
Status WriteTemplateLibrary(const std::string& path, const std::vector<ShapeTemplate>& templates);

// Reads every template back, in the order written.
StatusOr<std::vector<ShapeTemplate>> ReadTemplateLibrary(const std::string& path);

}  // namespace graindem
