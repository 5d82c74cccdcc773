// The member spheres of rigid clumps as the contact kernels see them: world positions and arms
// derived from their bodies each step (a member's velocity V + ω × arm is formed by the kernel
// only for the contacts that touch), and the forces the kernels put on them summed back on the
// bodies. A world of plain spheres has none of this (a sphere is its own body).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"
#include "engine/physics/neighbor_list.h"
#include "engine/physics/wall_contacts.h"

namespace graindem {

class ClumpMembers {
 public:
  ClumpMembers() = default;
  ClumpMembers(const Bodies& bodies, const MemberSpheres& members);

  // Member positions and arms from the bodies — of the active members only once SetActive has
  // chosen them (see there), of all members before — and the bodies' velocities and angular
  // velocities they move with. Returns a bound on the
  // largest squared displacement of a member since SetReference (the last neighbour build), or
  // +∞ when there is no reference yet. The bound is per body, |Δx_b| + 2 sin(θ/2) a_b (θ the
  // body's rotation since the reference, a_b its farthest member centre): it never
  // underestimates a member's displacement, and it costs one test per body instead of a read of
  // the reference and a test per member. A larger bound only rebuilds the list sooner, which
  // changes no result (the forces do not depend on when the list was built).
  double Update(const Bodies& bodies, const MemberSpheres& members, bool has_reference);
  // Records the body poses that the next Update measures displacements from.
  void SetReference(const Bodies& bodies);
  // After a neighbour build: the active members are those with a listed pair or a candidate wall
  // (ascending). No other member can touch anything before the next build, so the steps in
  // between derive only the active members' kinematics, the force pass visits only them
  // (contact_kernels.h, ContactKernelArgs::active) and the body sums take only their forces: the
  // others' are zero, and leaving out a +0 term changes no sum of the others (a sum that starts
  // at +0 is never −0), so the results are bitwise those of visiting every member. A member of a
  // settled bed's clump is active where it meets a neighbour: 55 % of the members of the paper's
  // 30-member clumps.
  // `block` is the force pass's block of spheres (kContactBlock).
  void SetActive(const Bodies& bodies, const NeighborList& neighbors, const WallContacts& walls,
                 Index block);
  const Index* active() const { return active_.data(); }
  Index active_count() const { return static_cast<Index>(active_.size()); }
  // Per block of `block` members: its active members are active()[start[blk] .. start[blk+1]).
  const Index* block_active_start() const { return block_active_start_.data(); }
  // Per body: its active members are active()[start[b] .. start[b+1]).
  const Index* body_active_start() const { return body_active_start_.data(); }
  // The kinematics of every member, including those the steps since SetActive skipped (for
  // the neighbour build and for readers of member positions).
  void Complete(const Bodies& bodies, const MemberSpheres& members) const;
  // Body force and torque = Σ member forces, Σ (arm × force + member torque), plus the weight.
  // For a world that visits every member (WorldSettings::skip_idle_members false); the indexed
  // kernels form the same sums in their second pass (ContactKernelArgs::body_force).
  void ReduceForces(Bodies& bodies, const Vec3& gravity) const;

  // Current positions of the members the last Update derived (all of them after Complete).
  const Vec3* position() const { return position_.data(); }
  // Per member, its centre's offset from the body's centre in the world frame, R · offset [m]
  // (position = body position + arm). Member velocity = body_velocity()[b] +
  // body_angular_velocity()[b] × arm (contact_kernels.h, ContactKernelArgs::arm).
  const Vec3* arm() const { return arm_.data(); }
  // Per body: the velocity and angular velocity at the last Update or Complete (the kinematics
  // the members were placed with; a later final kick does not move them until the next Update).
  const Vec3* body_velocity() const { return placed_velocity_.data(); }
  const Vec3* body_angular_velocity() const { return placed_omega_.data(); }
  // Mass of each member's body: the inertia a contact on that member moves.
  const double* body_mass() const { return body_mass_.data(); }
  // Largest member radius of each member's body: small members sit inside the clump's
  // envelope, so a contact is refused only once it overlaps by the envelope's scale.
  const double* overlap_limit() const { return overlap_limit_.data(); }
  Vec3* force() { return force_.data(); }
  Vec3* torque() { return torque_.data(); }
  // Per member: 1 where a contact touched it in the last force pass (ContactKernelArgs::touched).
  std::uint8_t* touched() { return touched_.data(); }

 private:
  // Position and arm of the members of body b from it, and the body's velocities (bitwise the
  // same values whichever pass derives them).
  void Place(const Bodies& bodies, const MemberSpheres& members, Index b, Index m_begin,
             Index m_end, const Index* subset) const;

  // Derived from the bodies, so refreshed by const Complete.
  mutable std::vector<Vec3> position_, arm_, placed_velocity_, placed_omega_;
  mutable bool partial_ = false;  // some members' kinematics are older than the last Update
  std::vector<Vec3> force_, torque_;
  std::vector<std::uint8_t> touched_;
  bool has_active_ = false;
  std::vector<Index> active_, body_active_start_, block_active_start_;
  std::vector<double> body_mass_, overlap_limit_;
  std::vector<double> reach_;  // per body: largest |member offset| [m]
  std::vector<Vec3> reference_position_;
  std::vector<Quat> reference_orientation_;
};

}  // namespace graindem
