// Axis-aligned bounding box: the sampling domain of the Monte Carlo mass properties (paper
// Fig. 5a) and a cheap reject test.
#pragma once

#include <limits>

#include "engine/geometry/vec.h"

namespace graindem {

struct Aabb {
  Vec3 lower = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 upper = Vec3::Constant(-std::numeric_limits<double>::infinity());

  void Extend(const Vec3& p) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  void Extend(const Vec3& center, double radius) {
    lower = lower.cwiseMin(center - Vec3::Constant(radius));
    upper = upper.cwiseMax(center + Vec3::Constant(radius));
  }
  bool empty() const { return !(lower.array() <= upper.array()).all(); }
  Vec3 size() const { return upper - lower; }
  double volume() const { return empty() ? 0.0 : size().prod(); }
  bool Contains(const Vec3& p) const {
    return (p.array() >= lower.array()).all() && (p.array() <= upper.array()).all();
  }
};

}  // namespace graindem
