// An infinite plane wall at rest: the box walls of specimens, shear boxes and beds.
#pragma once

#include <string>
#include <utility>

#include "engine/geometry/vec.h"
#include "engine/physics/walls.h"

namespace graindem {

// `normal` points into the space the particles fill (unit length); material 0.
inline Wall PlaneWall(std::string name, const Vec3& point, const Vec3& normal) {
  Wall w;
  w.name = std::move(name);
  w.kind = WallKind::kPlane;
  w.point = point;
  w.normal = normal;
  w.material = 0;
  return w;
}

}  // namespace graindem
