#include "engine/geometry/triangle_mesh.h"

#include <cstdint>
#include <unordered_map>

namespace graindem {
namespace {

std::uint64_t EdgeKey(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
         static_cast<std::uint32_t>(to);
}

}  // namespace

std::string DescribeWatertightnessDefect(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return "the mesh has no triangles";
  const int n = static_cast<int>(mesh.vertices.size());
  // Directed edge -> number of uses. A closed, consistently oriented surface uses each directed
  // edge exactly once and its reverse exactly once.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= n) {
        return "triangle " + std::to_string(t) + " refers to vertex " + std::to_string(tri[k]) +
               " of " + std::to_string(n);
      }
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      return "triangle " + std::to_string(t) + " repeats a vertex";
    }
    for (int k = 0; k < 3; ++k) {
      if (++directed[EdgeKey(tri[k], tri[(k + 1) % 3])] > 1) {
        return "edge " + std::to_string(tri[k]) + "-" + std::to_string(tri[(k + 1) % 3]) +
               " is traversed twice in the same direction (inconsistent orientation or "
               "non-manifold edge)";
      }
    }
  }
  for (const auto& [key, count] : directed) {
    const int from = static_cast<int>(key >> 32);
    const int to = static_cast<int>(key & 0xffffffffu);
    if (!directed.contains(EdgeKey(to, from))) {
      return "edge " + std::to_string(from) + "-" + std::to_string(to) +
             " borders only one triangle (the surface has a hole)";
    }
  }
  return {};
}

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (const auto& tri : mesh.triangles) {
    const Vec3& a = mesh.vertices[tri[0]];
    area += 0.5 * (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a).norm();
  }
  return area;
}

std::vector<Vec3> AreaWeightedVertexNormals(const TriangleMesh& mesh) {
  std::vector<Vec3> normals(mesh.vertices.size(), Vec3::Zero());
  for (const auto& tri : mesh.triangles) {
    const Vec3& a = mesh.vertices[tri[0]];
    // The cross product's length is twice the area: weighting by it is area weighting.
    const Vec3 n = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
    for (int k = 0; k < 3; ++k) normals[tri[k]] += n;
  }
  for (Vec3& n : normals) {
    const double len = n.norm();
    if (len > 0) n /= len;
  }
  return normals;
}

}  // namespace graindem
