// XDMF sidecars: a small XML file next to each HDF5 result file that tells ParaView (and any
// XDMF 3 reader) where the particles, bodies, walls and force chains are inside it, so the HDF5
// file opens directly as points, quads and line segments with their attributes — no copy of
// the data. Layout and the ParaView steps: docs/visualisation.md.
//
// Every writer of a result file (run, specimen, shear result, campaign) calls
// WriteXdmfSidecar after renaming its file into place; `graindem xdmf FILE.h5` does the same
// for an existing file. The sidecar only describes datasets that exist in the file (their
// shapes and types are read from it), so a file of an older layout gets the grids it supports.
#pragma once

#include <array>
#include <string>

#include "engine/core/status.h"
#include "engine/geometry/vec.h"
#include "engine/physics/walls.h"

namespace graindem {

// `dir/name.h5` → `dir/name.xdmf` (any other name: `name` + ".xdmf").
std::string XdmfSidecarPath(const std::string& h5_path);

// Writes the sidecar of a graindem HDF5 file (run, specimen, direct shear result, campaign or
// template library), under a temporary name renamed on success. NotFound if the file does not
// exist, InvalidArgument if it is not a graindem file.
Status WriteXdmfSidecar(const std::string& h5_path);

// The quad drawn for a wall, corners in order around it [m]: a plate's own rectangle; an
// infinite plane as the rectangle it cuts from the box [lo, hi] when its normal is along an
// axis, otherwise as a square of the box's half diagonal around the box centre's projection.
std::array<Vec3, 4> WallQuadCorners(const Wall& wall, const Vec3& box_lo, const Vec3& box_hi);

// Rotation vector (unit axis × angle, angle in [0, π]) of a unit quaternion [rad].
Vec3 RotationVector(const Quat& q);

}  // namespace graindem
