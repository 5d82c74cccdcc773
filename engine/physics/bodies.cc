#include "engine/physics/bodies.h"

#include <numbers>

namespace graindem {

Index AddSphereBody(Bodies& bodies, MemberSpheres& members, const Vec3& position,
                    const Vec3& velocity, const Vec3& angular_velocity, double radius,
                    double density, Index material) {
  const double volume = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double mass = density * volume;
  const double moment = 0.4 * mass * radius * radius;
  const Index b = bodies.size();
  if (bodies.first_member.empty()) bodies.first_member.push_back(0);
  bodies.position.push_back(position);
  bodies.velocity.push_back(velocity);
  bodies.angular_velocity.push_back(angular_velocity);
  bodies.orientation.push_back(Quat::Identity());
  bodies.force.push_back(Vec3::Zero());
  bodies.torque.push_back(Vec3::Zero());
  bodies.mass.push_back(mass);
  bodies.volume.push_back(volume);
  bodies.inv_mass.push_back(1.0 / mass);
  bodies.inertia.push_back(Vec3::Constant(moment));
  bodies.inv_inertia.push_back(Vec3::Constant(1.0 / moment));
  members.body.push_back(b);
  members.radius.push_back(radius);
  members.material.push_back(material);
  members.offset.push_back(Vec3::Zero());
  bodies.first_member.push_back(members.size());
  return b;
}

Index AddClumpBody(Bodies& bodies, MemberSpheres& members, const Vec3& position,
                   const Vec3& velocity, const Vec3& angular_velocity, const Quat& orientation,
                   double mass, double volume, const Vec3& principal_inertia,
                   const std::vector<Vec3>& offsets, const std::vector<double>& radii,
                   Index material) {
  const Index b = bodies.size();
  if (bodies.first_member.empty()) bodies.first_member.push_back(0);
  bodies.position.push_back(position);
  bodies.velocity.push_back(velocity);
  bodies.angular_velocity.push_back(angular_velocity);
  bodies.orientation.push_back(orientation.normalized());
  bodies.force.push_back(Vec3::Zero());
  bodies.torque.push_back(Vec3::Zero());
  bodies.mass.push_back(mass);
  bodies.volume.push_back(volume);
  bodies.inv_mass.push_back(1.0 / mass);
  bodies.inertia.push_back(principal_inertia);
  bodies.inv_inertia.push_back(principal_inertia.cwiseInverse());
  for (size_t k = 0; k < offsets.size(); ++k) {
    members.body.push_back(b);
    members.radius.push_back(radii[k]);
    members.material.push_back(material);
    members.offset.push_back(offsets[k]);
  }
  bodies.first_member.push_back(members.size());
  return b;
}

}  // namespace graindem
