// Rigid walls: infinite planes and finite rectangular plates with prescribed velocity. Walls act
// on member spheres with the same contact law as sphere pairs ("granular wall": a surface of
// infinite radius and mass; LIGGGHTS `fix wall/gran`).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"

namespace graindem {

enum class WallKind { kPlane, kPlate };

struct Wall {
  std::string name;
  WallKind kind = WallKind::kPlane;
  Vec3 point = Vec3::Zero();   // plane: any point on it; plate: its centre [m]
  Vec3 normal = Vec3::UnitZ(); // unit. Plane: one-sided, pointing into the granular domain
  Vec3 axis_u = Vec3::UnitX(); // plate: first in-plane axis (unit, ⟂ normal)
  double half_u = 0.0;         // plate half sizes along axis_u and normal × axis_u [m]
  double half_v = 0.0;
  Vec3 velocity = Vec3::Zero();  // [m/s], may be changed between steps by a controller
  Index material = 0;
};

struct WallContactPoint {
  Vec3 normal;      // unit, from the wall towards the sphere centre
  double distance;  // centre-to-wall distance (signed for planes) [m]
};

// Nearest point of the wall surface to `centre`, if the sphere of `radius` touches it.
inline std::optional<WallContactPoint> TouchWall(const Wall& w, const Vec3& centre,
                                                 double radius) {
  if (w.kind == WallKind::kPlane) {
    const double d = (centre - w.point).dot(w.normal);
    if (d >= radius) return std::nullopt;
    return WallContactPoint{w.normal, d};
  }
  const Vec3 axis_v = w.normal.cross(w.axis_u);
  const Vec3 rel = centre - w.point;
  const double h = rel.dot(w.normal);
  if (std::abs(h) >= radius) return std::nullopt;
  const double u = std::clamp(rel.dot(w.axis_u), -w.half_u, w.half_u);
  const double v = std::clamp(rel.dot(axis_v), -w.half_v, w.half_v);
  const Vec3 delta = rel - u * w.axis_u - v * axis_v;
  const double d2 = delta.squaredNorm();
  if (d2 >= radius * radius) return std::nullopt;
  const double d = std::sqrt(d2);
  if (d == 0.0) return WallContactPoint{w.normal, 0.0};
  return WallContactPoint{delta / d, d};
}

}  // namespace graindem
