#include "engine/physics/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/physics/integrator.h"
#include "engine/physics/rigid_rotation.h"

namespace graindem {

World::World(MaterialTable materials, Bodies bodies, MemberSpheres members, std::vector<Wall> walls,
             const WorldSettings& settings)
    : materials_(std::move(materials)),
      bodies_(std::move(bodies)),
      members_(std::move(members)),
      walls_(std::move(walls)),
      settings_(settings) {
  for (Index b = 0; b < bodies_.size(); ++b) {
    const Index first = bodies_.first_member[b], count = bodies_.first_member[b + 1] - first;
    const Vec3& inertia = bodies_.inertia[b];
    const bool isotropic = inertia.x() == inertia.y() && inertia.y() == inertia.z();
    if (count != 1 || members_.offset[first].squaredNorm() != 0.0 || !isotropic) clumps_ = true;
  }
  if (clumps_) {
    const size_t nb = static_cast<size_t>(bodies_.size());
    angular_momentum_.resize(nb);
    for (size_t b = 0; b < nb; ++b) {
      angular_momentum_[b] = WorldAngularMomentum(bodies_.orientation[b], bodies_.inertia[b],
                                                  bodies_.angular_velocity[b]);
    }
    clump_members_ = ClumpMembers(bodies_, members_);
    max_displacement2_ = clump_members_.Update(bodies_, members_, false);
  }
  one_material_ = members_.size() > 0 ? members_.material[0] : -1;
  for (Index m : members_.material) {
    if (m != one_material_) one_material_ = -1;
  }
  double r_min = std::numeric_limits<double>::max();
  for (double r : members_.radius) r_min = std::min(r_min, r);
  max_step_travel_ = members_.size() > 0 ? 0.5 * r_min : std::numeric_limits<double>::max();
  if (settings_.neighbor_skin <= 0.0) {
    settings_.neighbor_skin = members_.size() > 0 ? 0.5 * r_min : 1e-3;
  }
  wall_contacts_ = WallContacts(members_.size(), static_cast<Index>(walls_.size()));
  SelectKernels();
}

void World::SetMaterials(MaterialTable materials) {
  materials_ = std::move(materials);
  SelectKernels();
}

void World::SelectKernels(bool force_general) {
  ContactTerms terms;
  terms.friction = force_general || materials_.any_friction();
  terms.rolling =
      settings_.rolling_resistance && (force_general || materials_.any_rolling_friction());
  terms.limit_force = settings_.limit_force;
  // Clump worlds add the weight per body when member forces are summed, not per member.
  const bool any_gravity = settings_.gravity.squaredNorm() > 0.0;
  const bool kernel_gravity = !clumps_ && (force_general || any_gravity);
  kernel_ = SelectContactKernel(terms, kernel_gravity, clumps_ && settings_.skip_idle_members,
                                clumps_);
  kernel_name_ = ContactKernelName(clumps_, terms, kernel_gravity || (clumps_ && any_gravity));
  forces_valid_ = false;
}

void World::InitialIntegrate() {
  if (!forces_valid_) {
    UpdateNeighbors();
    ComputeForces();
  }
  const double dt = settings_.time_step;
  if (clumps_) {
    InitialIntegrateClumps(bodies_, angular_momentum_, dt);
    max_displacement2_ = clump_members_.Update(bodies_, members_, neighbors_.built());
  } else {
    max_displacement2_ =
        InitialIntegrateSpheres(bodies_, dt, neighbors_.reference_position().data());
  }
  for (Wall& wall : walls_) wall.point += dt * wall.velocity;
  time_ += dt;
  ++step_;
}

void World::UpdateNeighbors() {
  const double skin = settings_.neighbor_skin;
  // Pairs: two spheres each moved ≤ skin/2 cannot have closed a gap of skin. Walls: a sphere
  // moved d_s and a wall d_w close a sphere–wall gap by at most d_s + d_w ≤ skin.
  if (neighbors_.built()) {
    const double d_s = std::sqrt(max_displacement2_);
    const double d_w = wall_contacts_.MaxWallTravel(walls_);
    if (d_s <= 0.5 * skin && d_s + d_w <= skin) return;
  }
  const Vec3* xs = sphere_positions();  // every member's, for the build
  neighbors_.Build(xs, members_.radius.data(), clumps_ ? members_.body.data() : nullptr,
                   members_.size(), skin);
  if (clumps_) clump_members_.SetReference(bodies_);
  max_displacement2_ = 0.0;
  pairs_.Resize(neighbors_.pair_count());
  wall_contacts_.Rebuild(walls_, xs, members_.radius.data(), skin);
  if (clumps_ && settings_.skip_idle_members) {
    clump_members_.SetActive(bodies_, neighbors_, wall_contacts_, kContactBlock);
  }
}

ContactKernelArgs World::KernelArgs() {
  ContactKernelArgs a;
  a.spheres = members_.size();
  // Clump worlds: the active members' kinematics, derived this step (clump_members.h).
  a.position = clumps_ ? clump_members_.position() : bodies_.position.data();
  if (clumps_ && settings_.skip_idle_members) {
    a.active = clump_members_.active();
    a.active_count = clump_members_.active_count();
    a.block_active_start = clump_members_.block_active_start();
    a.bodies = bodies_.size();
    a.body_active_start = clump_members_.body_active_start();
    a.body_position = bodies_.position.data();
    a.body_mass = bodies_.mass.data();
    a.body_force = bodies_.force.data();
    a.body_torque = bodies_.torque.data();
    a.touched = clump_members_.touched();
  }
  // Clump worlds: the bodies' velocities the members were placed with, and the members' arms.
  a.velocity = clumps_ ? clump_members_.body_velocity() : bodies_.velocity.data();
  a.angular_velocity =
      clumps_ ? clump_members_.body_angular_velocity() : bodies_.angular_velocity.data();
  if (clumps_) {
    a.member_body = members_.body.data();
    a.arm = clump_members_.arm();
  }
  a.mass = clumps_ ? clump_members_.body_mass() : bodies_.mass.data();
  a.radius = members_.radius.data();
  a.overlap_limit = overlap_limits();
  a.material = members_.material.data();
  a.one_material = one_material_;
  a.materials = &materials_;
  a.walls = &walls_;
  a.neighbors = &neighbors_;
  a.pairs = &pairs_;
  a.wall_contacts = &wall_contacts_;
  a.force = clumps_ ? clump_members_.force() : bodies_.force.data();
  a.torque = clumps_ ? clump_members_.torque() : bodies_.torque.data();
  a.gravity = settings_.gravity;
  a.dt = settings_.time_step;
  // The set-up computation at the start of a run (or after a kernel change) leaves the
  // tangential history as it is, as LIGGGHTS' setup does.
  a.update_shear = forces_valid_;
  return a;
}

void World::ComputeForces() {
  deep_overlap_ = kernel_(KernelArgs());
  // The indexed kernels sum the members on their bodies themselves.
  if (clumps_ && !settings_.skip_idle_members) {
    clump_members_.ReduceForces(bodies_, settings_.gravity);
  }
  forces_valid_ = true;
}

StepGuards World::guards() const {
  return StepGuards{settings_.max_speed, max_step_travel_, settings_.time_step};
}

Status World::FinalIntegrate() {
  const StepGuards g = guards();
  const double limit2 = g.SpeedLimitSquared();
  const bool bad =
      clumps_ ? FinalIntegrateClumps(bodies_, angular_momentum_, settings_.time_step, limit2)
              : FinalIntegrateSpheres(bodies_, settings_.time_step, limit2);
  if (deep_overlap_) {
    const OverlapView view{sphere_positions(), members_.radius.data(), overlap_limits(),
                           members_.body.data(), members_.size()};
    return ReportDeepOverlap(view, neighbors_, walls_, wall_contacts_, clock());
  }
  if (bad) return ReportBlowUp(bodies_, g, clock());
  return CheckWallSpeeds(walls_, g, clock());
}

Status World::Step() {
  InitialIntegrate();
  UpdateNeighbors();
  ComputeForces();
  return FinalIntegrate();
}

double World::TranslationalKineticEnergy() const {
  double e = 0.0;
  for (Index b = 0; b < bodies_.size(); ++b) {
    e += 0.5 * bodies_.mass[b] * bodies_.velocity[b].squaredNorm();
  }
  return e;
}

double World::RotationalKineticEnergy() const {
  double e = 0.0;
  for (Index b = 0; b < bodies_.size(); ++b) {
    // ω in the body frame: ωb = q⁻¹ ω q; E = ½ Σ I_k ωb_k².
    const Vec3 wb = bodies_.orientation[b].conjugate() * bodies_.angular_velocity[b];
    e += 0.5 * bodies_.inertia[b].dot(wb.cwiseProduct(wb));
  }
  return e;
}

}  // namespace graindem
