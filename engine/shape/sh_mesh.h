// Watertight triangle mesh of an SH surface (paper §3.1 step 1): the vertices of a unit
// icosphere of the chosen level, each pushed out to r(u)·u. The icosphere's connectivity is
// kept, so the mesh is closed and consistently oriented by construction, and every
// tetrahedron (centre, triangle) has positive volume as long as r > 0.
#pragma once

#include <vector>

#include "engine/core/status.h"
#include "engine/geometry/triangle_mesh.h"
#include "engine/shape/sh_surface.h"

namespace graindem {

struct ShMesh {
  TriangleMesh mesh;                 // in the surface's coordinates (centre at the origin)
  std::vector<Vec3> outward_normals;  // analytic unit normals at the vertices (from ∇r)
  int level = 0;
};

// A surface r(θ, φ) describes a valid star-shaped solid only where r > 0. Negative or zero
// radii (an over-shooting truncated expansion, a corrupted file) are detected on the mesh and
// on a probe one level finer, and reported as an error naming the direction and the value.
StatusOr<ShMesh> MeshShSurface(const ShSurface& surface, int level);

}  // namespace graindem
