#include "engine/geometry/convex_hull.h"

#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace graindem {
namespace {

struct Face {
  std::array<int, 3> v;
  Vec3 normal;    // unit, outward
  double offset;  // normal · x on the face plane
  bool alive = true;
};

Face MakeFace(const std::vector<Vec3>& p, int a, int b, int c) {
  Face f;
  f.v = {a, b, c};
  f.normal = (p[b] - p[a]).cross(p[c] - p[a]);
  const double len = f.normal.norm();
  if (len > 0) f.normal /= len;
  f.offset = f.normal.dot(p[a]);
  return f;
}

std::uint64_t Key(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
         static_cast<std::uint32_t>(to);
}

}  // namespace

StatusOr<TriangleMesh> ConvexHull(const std::vector<Vec3>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 4) return InvalidArgument("convex hull needs at least 4 points, got " + std::to_string(n));
  Vec3 lower = points[0], upper = points[0];
  for (const Vec3& p : points) {
    if (!p.allFinite()) return InvalidArgument("convex hull: a point is not finite");
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  const double scale = (upper - lower).norm();
  const double eps = 1e-10 * scale;

  // Initial tetrahedron from extreme points, so it is as far from degenerate as the data allow.
  int i0 = 0;
  for (int i = 1; i < n; ++i) {
    if (points[i].x() < points[i0].x()) i0 = i;
  }
  int i1 = i0;
  double best = 0;
  for (int i = 0; i < n; ++i) {
    const double d = (points[i] - points[i0]).squaredNorm();
    if (d > best) best = d, i1 = i;
  }
  const Vec3 line = (points[i1] - points[i0]).normalized();
  int i2 = i0;
  best = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 d = points[i] - points[i0];
    const double off = (d - d.dot(line) * line).norm();
    if (off > best) best = off, i2 = i;
  }
  if (best <= eps) return InvalidArgument("convex hull: all points lie on one line");
  const Vec3 plane = (points[i1] - points[i0]).cross(points[i2] - points[i0]).normalized();
  int i3 = i0;
  best = 0;
  for (int i = 0; i < n; ++i) {
    const double off = std::abs(plane.dot(points[i] - points[i0]));
    if (off > best) best = off, i3 = i;
  }
  if (best <= eps) return InvalidArgument("convex hull: all points lie in one plane");

  std::vector<Face> faces;
  const Vec3 inside = 0.25 * (points[i0] + points[i1] + points[i2] + points[i3]);
  auto add_oriented = [&](int a, int b, int c) {
    Face f = MakeFace(points, a, b, c);
    if (f.normal.dot(inside) > f.offset) f = MakeFace(points, a, c, b);
    faces.push_back(f);
  };
  add_oriented(i0, i1, i2);
  add_oriented(i0, i1, i3);
  add_oriented(i0, i2, i3);
  add_oriented(i1, i2, i3);

  std::vector<int> visible;
  std::unordered_set<std::uint64_t> visible_edges;
  for (int p = 0; p < n; ++p) {
    if (p == i0 || p == i1 || p == i2 || p == i3) continue;
    visible.clear();
    for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
      if (faces[f].alive && faces[f].normal.dot(points[p]) - faces[f].offset > eps) {
        visible.push_back(f);
      }
    }
    if (visible.empty()) continue;  // inside or on the current hull
    visible_edges.clear();
    for (int f : visible) {
      const auto& v = faces[f].v;
      for (int k = 0; k < 3; ++k) visible_edges.insert(Key(v[k], v[(k + 1) % 3]));
    }
    for (int f : visible) {
      faces[f].alive = false;
      const auto v = faces[f].v;
      // A horizon edge is one whose neighbour across it is not visible; the new face keeps the
      // edge's direction, so orientation stays consistent.
      for (int k = 0; k < 3; ++k) {
        const int a = v[k], b = v[(k + 1) % 3];
        if (!visible_edges.contains(Key(b, a))) faces.push_back(MakeFace(points, a, b, p));
      }
    }
    if (faces.size() > 8 * static_cast<size_t>(n) + 64) {
      std::erase_if(faces, [](const Face& f) { return !f.alive; });
    }
  }
  TriangleMesh hull;
  hull.vertices = points;
  for (const Face& f : faces) {
    if (f.alive) hull.triangles.push_back(f.v);
  }
  return hull;
}

}  // namespace graindem
