// The member spheres of rigid clumps as the contact kernels see them: world positions and
// velocities derived from their bodies each step, and the forces the kernels put on them summed
// back on the bodies. A world of plain spheres has none of this (a sphere is its own body).
#pragma once

#include <vector>

#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"

namespace graindem {

class ClumpMembers {
 public:
  ClumpMembers() = default;
  ClumpMembers(const Bodies& bodies, const MemberSpheres& members);

  // Member positions, velocities and angular velocities from the bodies. Returns a bound on the
  // largest squared displacement of a member since SetReference (the last neighbour build), or
  // +∞ when there is no reference yet. The bound is per body, |Δx_b| + 2 sin(θ/2) a_b (θ the
  // body's rotation since the reference, a_b its farthest member centre): it never
  // underestimates a member's displacement, and it costs one test per body instead of a read of
  // the reference and a test per member. A larger bound only rebuilds the list sooner, which
  // changes no result (the forces do not depend on when the list was built).
  double Update(const Bodies& bodies, const MemberSpheres& members, bool has_reference);
  // Records the body poses that the next Update measures displacements from.
  void SetReference(const Bodies& bodies);
  // Body force and torque = Σ member forces, Σ (arm × force + member torque), plus the weight.
  void ReduceForces(Bodies& bodies, const Vec3& gravity) const;

  const Vec3* position() const { return position_.data(); }
  const Vec3* velocity() const { return velocity_.data(); }
  const Vec3* angular_velocity() const { return omega_.data(); }
  // Mass of each member's body: the inertia a contact on that member moves.
  const double* body_mass() const { return body_mass_.data(); }
  // Largest member radius of each member's body: small members sit inside the clump's
  // envelope, so a contact is refused only once it overlaps by the envelope's scale.
  const double* overlap_limit() const { return overlap_limit_.data(); }
  Vec3* force() { return force_.data(); }
  Vec3* torque() { return torque_.data(); }

 private:
  std::vector<Vec3> position_, velocity_, omega_, force_, torque_;
  std::vector<double> body_mass_, overlap_limit_;
  std::vector<double> reach_;  // per body: largest |member offset| [m]
  std::vector<Vec3> reference_position_;
  std::vector<Quat> reference_orientation_;
};

}  // namespace graindem
