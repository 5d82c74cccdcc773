// The DEM world: bodies, member spheres, walls, materials and the contact state, with the
// pieces of one velocity-Verlet step (the same splitting as LIGGGHTS `fix nve/sphere`):
//   InitialIntegrate: v += F/m dt/2, ω += T/I dt/2, x += v dt, walls move     (integrator.h)
//   UpdateNeighbors:  rebuild the Verlet list if any sphere moved more than skin/2
//                     (neighbor_list.h; the walls each sphere may touch: wall_contacts.h)
//   ComputeForces:    pair and wall contacts, gathered per body in fixed order
//                     (contact_kernels.h; clump members summed on bodies: clump_members.h)
//   FinalIntegrate:   v += F/m dt/2, ω += T/I dt/2, and the blow-up guards (stability_guards.h)
// Checkpoints and contact records: world_state.h (World::ExportState / ImportState / Contacts,
// in world_state.cc). Stages (engine/scenes/stage.h) call the pieces in a fixed element list.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"
#include "engine/physics/clump_members.h"
#include "engine/physics/contact_kernels.h"
#include "engine/physics/material.h"
#include "engine/physics/neighbor_list.h"
#include "engine/physics/stability_guards.h"
#include "engine/physics/wall_contacts.h"
#include "engine/physics/walls.h"
#include "engine/physics/world_state.h"

namespace graindem {

struct WorldSettings {
  Vec3 gravity = Vec3::Zero();  // [m/s²]
  double time_step = 0.0;       // [s]
  double neighbor_skin = 0.0;   // [m]; 0 → 0.5 × smallest member radius
  bool limit_force = false;     // clamp Fn ≥ 0 (LIGGGHTS limitForce on)
  bool rolling_resistance = false;
  double max_speed = 0.0;  // blow-up guard [m/s]; 0 → no speed guard (NaN still caught)
  // Clump worlds: between neighbour builds derive and visit only the members with a listed pair
  // or a candidate wall (ClumpMembers::SetActive); bitwise the same results as visiting every
  // member, which `false` does (the reference the skipping is tested and measured against).
  bool skip_idle_members = true;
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
  const std::vector<Vec3>& wall_forces() const { return wall_contacts_.wall_forces(); }
  const NeighborList& neighbors() const { return neighbors_; }
  std::string kernel_name() const { return kernel_name_; }
  // True when some body is a multi-sphere clump (or has an off-centre member or anisotropic
  // inertia): such worlds integrate orientation and gather member forces on bodies. A world of
  // plain spheres takes the sphere path and pays nothing for clump support.
  bool has_clumps() const { return clumps_; }
  // Clump worlds: the member kinematics and which members the force pass visits.
  const ClumpMembers& clump_members() const { return clump_members_; }
  // Current world positions of the member spheres.
  const Vec3* sphere_positions() const {
    if (!clumps_) return bodies_.position.data();
    clump_members_.Complete(bodies_, members_);
    return clump_members_.position();
  }

  WorldState ExportState() const;
  // Restores a state exported from a world built from the same scene (same bodies and walls);
  // a state of other bodies (WorldState::bodies_digest) is refused.
  Status ImportState(const WorldState& state);
  // FNV-1a of the bit patterns of every body's mass and principal moments, its member range,
  // and every member's radius and offset, in order.
  std::uint64_t BodiesDigest() const;

  // Translational and rotational kinetic energy [J].
  double TranslationalKineticEnergy() const;
  double RotationalKineticEnergy() const;
  // Contacts of the last force computation.
  std::vector<ContactRecord> Contacts() const;

 private:
  // Overlap at or above which a contact is refused, per member sphere: its radius, or for a clump
  // member the largest member radius of its body (small members sit inside the clump's envelope).
  const double* overlap_limits() const {
    return clumps_ ? clump_members_.overlap_limit() : members_.radius.data();
  }
  ContactKernelArgs KernelArgs();
  StepGuards guards() const;
  StepClock clock() const { return {step_, time_}; }

  MaterialTable materials_;
  Index one_material_ = -1;  // the material of every member sphere, or −1 when they differ
  Bodies bodies_;
  MemberSpheres members_;
  std::vector<Wall> walls_;
  WorldSettings settings_;
  double time_ = 0.0;
  std::int64_t step_ = 0;
  bool forces_valid_ = false;

  bool clumps_ = false;
  std::vector<Vec3> angular_momentum_;  // world frame, per body (clump worlds)
  ClumpMembers clump_members_;          // clump worlds only
  // Set by the force computation when some contact overlaps by at least the smaller overlap
  // limit of its two spheres (a wall: the sphere's): the Hertz contact is no longer resolved.
  bool deep_overlap_ = false;
  // Half the smallest member radius [m]: no body or wall may move farther in one step (a longer
  // step could carry a sphere through a contact between two force evaluations).
  double max_step_travel_ = 0.0;

  NeighborList neighbors_;
  double max_displacement2_ = 0.0;
  PairContacts pairs_;
  WallContacts wall_contacts_;

  ContactKernel kernel_ = nullptr;
  std::string kernel_name_;
};

}  // namespace graindem
