// The DEM world: bodies, member spheres, walls, materials and the contact state, with the
// pieces of one velocity-Verlet step (the same splitting as LIGGGHTS `fix nve/sphere`):
//   InitialIntegrate: v += F/m dt/2, ω += T/I dt/2, x += v dt, walls move
//   UpdateNeighbors:  rebuild the Verlet list if any sphere moved more than skin/2
//   ComputeForces:    pair and wall contacts into a buffer, gathered per body in fixed order
//   FinalIntegrate:   v += F/m dt/2, ω += T/I dt/2, and the blow-up guard
// Stages (engine/scenes/stage.h) call these in a fixed element list.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"
#include "engine/physics/hertz_mindlin.h"
#include "engine/physics/material.h"
#include "engine/physics/neighbor_list.h"
#include "engine/physics/walls.h"

namespace graindem {

struct WorldSettings {
  Vec3 gravity = Vec3::Zero();   // [m/s²]
  double time_step = 0.0;        // [s]
  double neighbor_skin = 0.0;    // [m]; 0 → 0.5 × smallest member radius
  bool limit_force = false;      // clamp Fn ≥ 0 (LIGGGHTS limitForce on)
  bool rolling_resistance = false;
  double max_speed = 0.0;        // blow-up guard [m/s]; 0 → no speed guard (NaN still caught)
};

// One contact, for snapshots and analysis. `j` is −1 − wall index for a wall contact.
struct ContactRecord {
  Index i = 0;            // member sphere
  Index j = 0;            // member sphere, or −1 − wall index
  Index body_i = 0;
  Index body_j = -1;      // −1 for walls
  Vec3 point;             // contact point [m]
  Vec3 normal;            // unit, from j to i
  double overlap = 0.0;   // [m]
  double normal_force = 0.0;  // [N], signed
  Vec3 tangential_force;      // [N], on i
};

// Everything needed to continue a run bit for bit (checkpoint / restart): the dynamic state of
// bodies and walls, the forces of the last step, and the tangential history of every contact.
// The neighbour list is not part of it: results do not depend on when the list was built.
struct WorldState {
  double time = 0.0;
  std::int64_t step = 0;
  std::vector<Vec3> position, velocity, angular_velocity, force, torque;
  std::vector<Quat> orientation;
  std::vector<Vec3> angular_momentum;  // world frame; clump worlds only
  std::vector<Vec3> wall_point, wall_velocity;
  std::vector<Index> pair_i, pair_j;  // member spheres of contacts with history
  std::vector<Vec3> pair_shear;
  std::vector<Index> wall_sphere, wall_index;  // sphere–wall contacts with history
  std::vector<Vec3> wall_shear;
};

class World {
 public:
  World(MaterialTable materials, Bodies bodies, MemberSpheres members, std::vector<Wall> walls,
        const WorldSettings& settings);

  // Chooses the force kernel for the current materials and settings (call again after changing
  // them, e.g. when friction is reset between stages). Tests may force the general kernel.
  void SelectKernels(bool force_general = false);
  void SetMaterials(MaterialTable materials);

  void InitialIntegrate();
  void UpdateNeighbors();
  void ComputeForces();
  // Returns a non-OK status naming the step and the body on NaN/Inf, runaway speed or a speed
  // that would carry it more than half the smallest radius in one step, or the
  // two spheres of a contact whose overlap reached the smaller radius (the Hertz law assumes
  // overlaps much smaller than the radii; a centre on or past the other surface, or past a
  // two-sided plate, is a run that no longer means anything).
  Status FinalIntegrate();
  // One whole step: the four pieces above.
  Status Step();

  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  double time_step() const { return settings_.time_step; }
  const WorldSettings& settings() const { return settings_; }

  Bodies& bodies() { return bodies_; }
  const Bodies& bodies() const { return bodies_; }
  const MemberSpheres& members() const { return members_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const MaterialTable& materials() const { return materials_; }
  // Total force each wall received from the spheres in the last force computation [N].
  const std::vector<Vec3>& wall_forces() const { return wall_force_; }
  const NeighborList& neighbors() const { return neighbors_; }
  std::string kernel_name() const { return kernel_name_; }
  // True when some body is a multi-sphere clump (or has an off-centre member or anisotropic
  // inertia): such worlds integrate orientation and gather member forces on bodies. A world of
  // plain spheres takes the sphere path and pays nothing for clump support.
  bool has_clumps() const { return clumps_; }
  // Current world positions of the member spheres.
  const Vec3* sphere_positions() const {
    return clumps_ ? member_position_.data() : bodies_.position.data();
  }

  WorldState ExportState() const;
  // Restores a state exported from a world built from the same scene (same bodies and walls).
  Status ImportState(const WorldState& state);

  // Translational and rotational kinetic energy [J].
  double TranslationalKineticEnergy() const;
  double RotationalKineticEnergy() const;
  // Contacts of the last force computation.
  std::vector<ContactRecord> Contacts() const;

 private:
  template <bool kFriction, bool kRolling, bool kLimitForce, bool kGravity>
  void ComputeSphereForces();
  Status ReportBlowUp() const;
  Status ReportDeepOverlap() const;
  // Overlap at or above which a contact is refused, per member sphere: its radius, or for a clump
  // member the largest member radius of its body (small members sit inside the clump's envelope).
  const double* overlap_limits() const {
    return clumps_ ? member_overlap_limit_.data() : members_.radius.data();
  }
  // Clumps: member positions/velocities from the bodies (and the largest member displacement
  // since the last neighbour build); member forces and torques summed on the bodies.
  void UpdateMembers();
  void ReduceMemberForces();

  MaterialTable materials_;
  Bodies bodies_;
  MemberSpheres members_;
  std::vector<Wall> walls_;
  WorldSettings settings_;
  double time_ = 0.0;
  std::int64_t step_ = 0;
  bool forces_valid_ = false;

  bool clumps_ = false;
  std::vector<Vec3> angular_momentum_;  // world frame, per body (clump worlds)
  std::vector<Vec3> member_position_, member_velocity_, member_omega_, member_force_,
      member_torque_;
  std::vector<double> member_mass_;  // mass of the member's body
  std::vector<double> member_overlap_limit_;  // largest member radius of the member's body
  // Set by the force computation when some contact overlaps by at least the smaller overlap
  // limit of its two spheres (a wall: the sphere's): the Hertz contact is no longer resolved.
  bool deep_overlap_ = false;
  // Half the smallest member radius [m]: no body or wall may move farther in one step (a longer
  // step could carry a sphere through a contact between two force evaluations).
  double max_step_travel_ = 0.0;

  NeighborList neighbors_;
  double max_displacement2_ = 0.0;
  // Per-pair buffer of the j side (force on i, torque on j), valid where pair_touching_ is set.
  std::vector<Vec3> pair_force_, pair_torque_j_;
  std::vector<std::uint8_t> pair_touching_;
  // Per sphere × wall: tangential history and the force on the sphere (valid where touching).
  std::vector<Vec3> wall_shear_, wall_contact_force_;
  std::vector<std::uint8_t> wall_touching_;
  // Walls each sphere may touch until the next rebuild (CSR), and wall positions at the rebuild.
  std::vector<Index> wall_candidate_start_, wall_candidates_;
  std::vector<Vec3> wall_reference_;
  std::vector<Vec3> block_wall_force_;
  std::vector<Vec3> wall_force_;

  using Kernel = void (World::*)();
  Kernel kernel_ = nullptr;
  std::string kernel_name_;
};

}  // namespace graindem
