// A clump: rigid union of overlapping member spheres (OMCM, paper §3). The union is the
// solid; overlaps count once.
#pragma once

#include <vector>

#include "engine/geometry/aabb.h"
#include "engine/geometry/sphere.h"

namespace graindem {

struct Clump {
  std::vector<Sphere> spheres;

  bool Contains(const Vec3& p) const {
    for (const Sphere& s : spheres) {
      if ((p - s.center).squaredNorm() <= s.radius * s.radius) return true;
    }
    return false;
  }
  Aabb BoundingBox() const {
    Aabb box;
    for (const Sphere& s : spheres) box.Extend(s.center, s.radius);
    return box;
  }
};

}  // namespace graindem
