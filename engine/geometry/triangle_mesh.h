// Indexed triangle mesh. Triangles are counter-clockwise seen from outside, so that the
// right-hand normal points out of the enclosed volume.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/geometry/vec.h"

namespace graindem {

struct TriangleMesh {
  std::vector<Vec3> vertices;                 // [m]
  std::vector<std::array<int, 3>> triangles;  // vertex indices, outward orientation
};

// Checks that the mesh bounds a volume: every index is valid, no triangle is degenerate in its
// indices, and every undirected edge is used by exactly two triangles that traverse it in
// opposite directions (closed, consistently oriented, edge-manifold). Returns an empty string
// when the mesh is watertight, otherwise a sentence naming the first defect found.
std::string DescribeWatertightnessDefect(const TriangleMesh& mesh);

// Total surface area [m²].
double SurfaceArea(const TriangleMesh& mesh);

// Area-weighted outward vertex normals (unit length); for meshes without an analytic surface.
std::vector<Vec3> AreaWeightedVertexNormals(const TriangleMesh& mesh);

}  // namespace graindem
