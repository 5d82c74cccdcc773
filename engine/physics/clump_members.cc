#include "engine/physics/clump_members.h"

#include <algorithm>
#include <limits>

#include "engine/physics/parallel.h"

namespace graindem {

ClumpMembers::ClumpMembers(const Bodies& bodies, const MemberSpheres& members) {
  const size_t nm = static_cast<size_t>(members.size());
  position_.resize(nm);
  velocity_.resize(nm);
  omega_.resize(nm);
  force_.assign(nm, Vec3::Zero());
  torque_.assign(nm, Vec3::Zero());
  body_mass_.resize(nm);
  for (size_t m = 0; m < nm; ++m) body_mass_[m] = bodies.mass[members.body[m]];
  overlap_limit_.assign(nm, 0.0);
  for (Index b = 0; b < bodies.size(); ++b) {
    double largest = 0.0;
    for (Index m = bodies.first_member[b]; m < bodies.first_member[b + 1]; ++m) {
      largest = std::max(largest, members.radius[m]);
    }
    for (Index m = bodies.first_member[b]; m < bodies.first_member[b + 1]; ++m) {
      overlap_limit_[m] = largest;
    }
  }
}

double ClumpMembers::Update(const Bodies& bodies, const MemberSpheres& members,
                            const Vec3* reference) {
  const Index n = bodies.size();
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    const Mat3 rot = bodies.orientation[b].toRotationMatrix();  // once per body, not member
    const Vec3& xb = bodies.position[b];
    const Vec3& vb = bodies.velocity[b];
    const Vec3& wb = bodies.angular_velocity[b];
    for (Index m = bodies.first_member[b]; m < bodies.first_member[b + 1]; ++m) {
      const Vec3 arm = rot * members.offset[m];
      position_[m] = xb + arm;
      velocity_[m] = vb + wb.cross(arm);
      omega_[m] = wb;
      if (reference != nullptr) {
        worst = std::max(worst, (position_[m] - reference[m]).squaredNorm());
      }
    }
  }
  return reference != nullptr ? worst : std::numeric_limits<double>::infinity();
}

void ClumpMembers::ReduceForces(Bodies& bodies, const Vec3& gravity) const {
  const Index n = bodies.size();
  const bool weight = gravity.squaredNorm() > 0.0;
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (Index m = bodies.first_member[b]; m < bodies.first_member[b + 1]; ++m) {
      f += force_[m];
      t += (position_[m] - bodies.position[b]).cross(force_[m]) + torque_[m];
    }
    if (weight) f += bodies.mass[b] * gravity;
    bodies.force[b] = f;
    bodies.torque[b] = t;
  }
}

}  // namespace graindem
