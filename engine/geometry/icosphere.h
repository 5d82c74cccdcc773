// Unit icosphere: the regular icosahedron with each triangle split into four, `level` times,
// and the new vertices pushed onto the unit sphere. Level L has 10·4^L + 2 vertices and
// 20·4^L triangles, nearly uniform in area, with no pole clustering (unlike a θ–φ grid).
#pragma once

#include "engine/geometry/triangle_mesh.h"

namespace graindem {

// Level 0 is the icosahedron itself; levels above 8 (1.3 M triangles) are refused by returning
// an empty mesh, since no shape pipeline step needs them.
TriangleMesh MakeUnitIcosphere(int level);

}  // namespace graindem
