#include "engine/analysis/stress.h"

namespace graindem {

double WallNormalStress(const World& world, Index wall, double area) {
  const size_t w = static_cast<size_t>(wall);
  return -world.wall_forces()[w].dot(world.walls()[w].normal) / area;
}

double WallForceAlong(const World& world, Index wall, const Vec3& direction) {
  return world.wall_forces()[static_cast<size_t>(wall)].dot(direction);
}

Mat3 ContactStressTensor(const World& world, const std::vector<ContactRecord>& contacts,
                         double volume) {
  Mat3 sigma = Mat3::Zero();
  const auto& x = world.bodies().position;
  for (const ContactRecord& c : contacts) {
    if (c.body_j < 0) continue;
    const Vec3 branch = x[static_cast<size_t>(c.body_i)] - x[static_cast<size_t>(c.body_j)];
    const Vec3 force = c.normal_force * c.normal + c.tangential_force;
    sigma += force * branch.transpose();
  }
  return sigma / volume;
}

}  // namespace graindem
