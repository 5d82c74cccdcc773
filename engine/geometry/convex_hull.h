// 3D convex hull by incremental construction: each point outside the current hull removes the
// faces it can see and is joined to their horizon. O(n·h) for n points and h hull faces, which
// is ample for the few thousand vertices of a particle mesh; used for the convexity descriptor.
#pragma once

#include <vector>

#include "engine/core/status.h"
#include "engine/geometry/triangle_mesh.h"

namespace graindem {

// Returns a closed, outward-oriented mesh whose vertices are the input points (points not on
// the hull are kept but unreferenced). Fails when fewer than four points are given or all
// points lie in one plane.
StatusOr<TriangleMesh> ConvexHull(const std::vector<Vec3>& points);

}  // namespace graindem
