// A sphere as a value: the member of a clump, or a probe in a geometric test.
#pragma once

#include "engine/geometry/vec.h"

namespace graindem {

struct Sphere {
  Vec3 center = Vec3::Zero();  // [m]
  double radius = 0.0;         // [m]
};

}  // namespace graindem
