// Small scenes shared by the engine tests.
#pragma once

#include <vector>

#include "engine/physics/world.h"

namespace graindem::testing {

inline Material PaperMaterial(double restitution = 0.3, double friction = 0.4) {
  return Material{"paper", 5e7, 0.15, restitution, friction, 0.0};
}

struct SphereInit {
  Vec3 position;
  Vec3 velocity = Vec3::Zero();
  Vec3 omega = Vec3::Zero();
  double radius = 1e-3;
  double density = 2600.0;
  Index material = 0;
};

inline World MakeWorld(const std::vector<Material>& materials, const std::vector<SphereInit>& s,
                       const std::vector<Wall>& walls, const WorldSettings& settings) {
  Bodies bodies;
  MemberSpheres members;
  for (const SphereInit& b : s) {
    AddSphereBody(bodies, members, b.position, b.velocity, b.omega, b.radius, b.density,
                  b.material);
  }
  return World(MaterialTable(materials), std::move(bodies), std::move(members), walls, settings);
}

inline Wall FloorPlane(double z = 0.0, Index material = 0) {
  Wall w;
  w.name = "floor";
  w.kind = WallKind::kPlane;
  w.point = Vec3(0, 0, z);
  w.normal = Vec3::UnitZ();
  w.material = material;
  return w;
}

}  // namespace graindem::testing
