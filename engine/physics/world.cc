#include "engine/physics/world.h"
#include "engine/physics/parallel.h"
#include "engine/physics/rigid_rotation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace graindem {
namespace {

// Spheres are gathered in fixed blocks so the wall-force sum has the same order for any thread
// count (results are bitwise independent of OMP_NUM_THREADS).
constexpr Index kGatherBlock = 256;

}  // namespace

World::World(MaterialTable materials, Bodies bodies, MemberSpheres members,
             std::vector<Wall> walls, const WorldSettings& settings)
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
    const size_t nm = static_cast<size_t>(members_.size());
    member_position_.resize(nm);
    member_velocity_.resize(nm);
    member_omega_.resize(nm);
    member_force_.assign(nm, Vec3::Zero());
    member_torque_.assign(nm, Vec3::Zero());
    member_mass_.resize(nm);
    for (size_t m = 0; m < nm; ++m) member_mass_[m] = bodies_.mass[members_.body[m]];
    member_overlap_limit_.assign(nm, 0.0);
    for (Index b = 0; b < bodies_.size(); ++b) {
      double largest = 0.0;
      for (Index m = bodies_.first_member[b]; m < bodies_.first_member[b + 1]; ++m) {
        largest = std::max(largest, members_.radius[m]);
      }
      for (Index m = bodies_.first_member[b]; m < bodies_.first_member[b + 1]; ++m) {
        member_overlap_limit_[m] = largest;
      }
    }
    UpdateMembers();
  }
  double r_min = std::numeric_limits<double>::max();
  for (double r : members_.radius) r_min = std::min(r_min, r);
  max_step_travel_ = members_.size() > 0 ? 0.5 * r_min : std::numeric_limits<double>::max();
  if (settings_.neighbor_skin <= 0.0) {
    settings_.neighbor_skin = members_.size() > 0 ? 0.5 * r_min : 1e-3;
  }
  const size_t n = static_cast<size_t>(members_.size());
  const size_t nw = walls_.size();
  wall_shear_.assign(n * nw, Vec3::Zero());
  wall_contact_force_.assign(n * nw, Vec3::Zero());
  wall_touching_.assign(n * nw, 0);
  wall_force_.assign(nw, Vec3::Zero());
  SelectKernels();
}

void World::SetMaterials(MaterialTable materials) {
  materials_ = std::move(materials);
  SelectKernels();
}

void World::SelectKernels(bool force_general) {
  const bool friction = force_general || materials_.any_friction();
  const bool rolling =
      settings_.rolling_resistance && (force_general || materials_.any_rolling_friction());
  const bool limit = settings_.limit_force;
  // Clump worlds add the weight per body when member forces are summed, not per member.
  const bool gravity = !clumps_ && (force_general || settings_.gravity.squaredNorm() > 0.0);
  // The explicit table of specialisations (friction × rolling × limit_force × gravity).
  static constexpr Kernel kTable[2][2][2][2] = {
      {{{&World::ComputeSphereForces<false, false, false, false>,
         &World::ComputeSphereForces<false, false, false, true>},
        {&World::ComputeSphereForces<false, false, true, false>,
         &World::ComputeSphereForces<false, false, true, true>}},
       {{&World::ComputeSphereForces<false, true, false, false>,
         &World::ComputeSphereForces<false, true, false, true>},
        {&World::ComputeSphereForces<false, true, true, false>,
         &World::ComputeSphereForces<false, true, true, true>}}},
      {{{&World::ComputeSphereForces<true, false, false, false>,
         &World::ComputeSphereForces<true, false, false, true>},
        {&World::ComputeSphereForces<true, false, true, false>,
         &World::ComputeSphereForces<true, false, true, true>}},
       {{&World::ComputeSphereForces<true, true, false, false>,
         &World::ComputeSphereForces<true, true, false, true>},
        {&World::ComputeSphereForces<true, true, true, false>,
         &World::ComputeSphereForces<true, true, true, true>}}}};
  kernel_ = kTable[friction][rolling][limit][gravity];
  const bool any_gravity = settings_.gravity.squaredNorm() > 0.0;
  kernel_name_ = std::string(clumps_ ? "clumps" : "spheres") + (friction ? "+friction" : "") +
                 (rolling ? "+rolling" : "") + (limit ? "+limit_force" : "") +
                 (gravity || (clumps_ && any_gravity) ? "+gravity" : "");
  forces_valid_ = false;
}

void World::InitialIntegrate() {
  if (!forces_valid_) {
    UpdateNeighbors();
    ComputeForces();
  }
  const double dt = settings_.time_step;
  const double half = 0.5 * dt;
  const Index n = bodies_.size();
  Vec3* x = bodies_.position.data();
  Vec3* v = bodies_.velocity.data();
  Vec3* w = bodies_.angular_velocity.data();
  const Vec3* f = bodies_.force.data();
  const Vec3* t = bodies_.torque.data();
  const double* inv_m = bodies_.inv_mass.data();
  const Vec3* inv_i = bodies_.inv_inertia.data();
  if (clumps_) {
    Quat* q = bodies_.orientation.data();
    Vec3* l = angular_momentum_.data();
    const Vec3* inertia = bodies_.inertia.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
    for (Index b = 0; b < n; ++b) {
      v[b] += (half * inv_m[b]) * f[b];
      l[b] += half * t[b];
      x[b] += dt * v[b];
      FreeRotation(inertia[b], l[b], dt, q[b]);
      w[b] = WorldAngularVelocity(q[b], inv_i[b], l[b]);
    }
    UpdateMembers();
  } else {
    const Vec3* ref = neighbors_.reference_position().data();
    double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n > kParallelThreshold)
    for (Index b = 0; b < n; ++b) {
      v[b] += (half * inv_m[b]) * f[b];
      w[b] += half * inv_i[b].cwiseProduct(t[b]);
      x[b] += dt * v[b];
      worst = std::max(worst, (x[b] - ref[b]).squaredNorm());
    }
    max_displacement2_ = worst;
  }
  for (Wall& wall : walls_) wall.point += dt * wall.velocity;
  time_ += dt;
  ++step_;
}

void World::UpdateMembers() {
  const Index n = bodies_.size();
  const Vec3* ref = neighbors_.built() ? neighbors_.reference_position().data() : nullptr;
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    const Mat3 rot = bodies_.orientation[b].toRotationMatrix();  // once per body, not member
    const Vec3& xb = bodies_.position[b];
    const Vec3& vb = bodies_.velocity[b];
    const Vec3& wb = bodies_.angular_velocity[b];
    for (Index m = bodies_.first_member[b]; m < bodies_.first_member[b + 1]; ++m) {
      const Vec3 arm = rot * members_.offset[m];
      member_position_[m] = xb + arm;
      member_velocity_[m] = vb + wb.cross(arm);
      member_omega_[m] = wb;
      if (ref != nullptr) worst = std::max(worst, (member_position_[m] - ref[m]).squaredNorm());
    }
  }
  max_displacement2_ = ref != nullptr ? worst : std::numeric_limits<double>::infinity();
}

void World::ReduceMemberForces() {
  const Index n = bodies_.size();
  const bool gravity = settings_.gravity.squaredNorm() > 0.0;
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (Index m = bodies_.first_member[b]; m < bodies_.first_member[b + 1]; ++m) {
      f += member_force_[m];
      t += (member_position_[m] - bodies_.position[b]).cross(member_force_[m]) + member_torque_[m];
    }
    if (gravity) f += bodies_.mass[b] * settings_.gravity;
    bodies_.force[b] = f;
    bodies_.torque[b] = t;
  }
}

void World::UpdateNeighbors() {
  const double skin = settings_.neighbor_skin;
  // Pairs: two spheres each moved ≤ skin/2 cannot have closed a gap of skin. Walls: a sphere
  // moved d_s and a wall d_w close a sphere–wall gap by at most d_s + d_w ≤ skin.
  if (neighbors_.built()) {
    const double d_s = std::sqrt(max_displacement2_);
    double d_w = 0.0;
    for (size_t w = 0; w < walls_.size(); ++w) {
      d_w = std::max(d_w, (walls_[w].point - wall_reference_[w]).norm());
    }
    if (d_s <= 0.5 * skin && d_s + d_w <= skin) return;
  }
  const Vec3* xs = sphere_positions();
  neighbors_.Build(xs, members_.radius.data(), clumps_ ? members_.body.data() : nullptr,
                   members_.size(), skin);
  max_displacement2_ = 0.0;
  const size_t p = static_cast<size_t>(neighbors_.pair_count());
  pair_force_.resize(p);
  pair_torque_j_.resize(p);
  // Every slot may hold history or force from before the rebuild: the next force computation
  // clears those that are not in contact.
  pair_touching_.assign(p, 1);

  // Walls each sphere may touch before the next rebuild; slots of the others are cleared.
  const Index n = members_.size();
  const Index nw = static_cast<Index>(walls_.size());
  wall_reference_.resize(walls_.size());
  for (size_t w = 0; w < walls_.size(); ++w) wall_reference_[w] = walls_[w].point;
  wall_candidate_start_.assign(static_cast<size_t>(n) + 1, 0);
  wall_candidates_.clear();
  for (Index s = 0; s < n; ++s) {
    for (Index w = 0; w < nw; ++w) {
      const size_t slot = static_cast<size_t>(s * nw + w);
      if (TouchWall(walls_[w], xs[s], members_.radius[s] + skin)) {
        wall_candidates_.push_back(w);
        wall_touching_[slot] = 1;
      } else if (wall_touching_[slot]) {
        wall_shear_[slot].setZero();
        wall_contact_force_[slot].setZero();
        wall_touching_[slot] = 0;
      }
    }
    wall_candidate_start_[s + 1] = static_cast<Index>(wall_candidates_.size());
  }
}

void World::ComputeForces() {
  // The set-up computation at the start of a run (or after a kernel change) leaves the
  // tangential history as it is, as LIGGGHTS' setup does.
  (this->*kernel_)();
  if (clumps_) ReduceMemberForces();
  forces_valid_ = true;
}

template <bool kFriction, bool kRolling, bool kLimitForce, bool kGravity>
void World::ComputeSphereForces() {
  const double dt = settings_.time_step;
  const bool update_shear = forces_valid_;
  const Index n = members_.size();
  const Index n_pairs = neighbors_.pair_count();
  // Per member sphere: a plain sphere is its body; a clump member has its own kinematics.
  const Vec3* x = sphere_positions();
  const Vec3* v = clumps_ ? member_velocity_.data() : bodies_.velocity.data();
  const Vec3* w = clumps_ ? member_omega_.data() : bodies_.angular_velocity.data();
  const double* m = clumps_ ? member_mass_.data() : bodies_.mass.data();
  const double* rad = members_.radius.data();
  const double* limit = overlap_limits();
  const Index* mat = members_.material.data();
  const Index* row_start = neighbors_.row_start().data();
  const Index* partner = neighbors_.partner().data();
  const Index* col_start = neighbors_.col_start().data();
  const Index* col_pair = neighbors_.col_pair().data();
  const Index* cand_start = wall_candidate_start_.data();
  const Index* cand = wall_candidates_.data();
  Vec3* shear = neighbors_.shear().data();
  std::uint8_t* touching = pair_touching_.data();
  Vec3* force = clumps_ ? member_force_.data() : bodies_.force.data();
  Vec3* torque = clumps_ ? member_torque_.data() : bodies_.torque.data();
  const Vec3 zero = Vec3::Zero();
  const Index nw = static_cast<Index>(walls_.size());
  const Index n_blocks = (n + kGatherBlock - 1) / kGatherBlock;
  block_wall_force_.assign(static_cast<size_t>(n_blocks * nw), Vec3::Zero());
  int deep = 0;

#pragma omp parallel if (n_pairs + n > kParallelThreshold)
  {
    // 1. Per sphere i, in fixed blocks: its row of pairs (i < j) and its walls. The i side of
    //    each pair is summed at once; the j side goes to the buffer (force on i, torque on j).
#pragma omp for schedule(static) reduction(| : deep)
    for (Index blk = 0; blk < n_blocks; ++blk) {
      const Index s_end = std::min(n, (blk + 1) * kGatherBlock);
      for (Index i = blk * kGatherBlock; i < s_end; ++i) {
        Vec3 f = zero, t = zero;
        const Vec3 xi = x[i];
        const double ri = rad[i];
        const double limit_i = limit[i];
        for (Index k = row_start[i]; k < row_start[i + 1]; ++k) {
          const Index j = partner[k];
          const Vec3 delta = xi - x[j];
          const double rsq = delta.squaredNorm();
          const double radsum = ri + rad[j];
          if (rsq >= radsum * radsum) {
            // Separated: clear the history once (most listed pairs stay apart for many steps;
            // the flag saves rewriting their buffers every step).
            if (touching[k]) {
              if constexpr (kFriction) shear[k].setZero();
              touching[k] = 0;
            }
            continue;
          }
          const double r = std::sqrt(rsq);
          const double overlap = radsum - r;
          if (overlap >= std::min(limit_i, limit[j])) deep = 1;
          ContactGeometry g;
          g.normal = delta / r;
          g.overlap = overlap;
          g.r_eff = ri * rad[j] / radsum;
          g.m_eff = m[i] * m[j] / (m[i] + m[j]);
          g.arm_i = ri - 0.5 * overlap;
          g.arm_j = rad[j] - 0.5 * overlap;
          const ContactKinematics kin{v[i] - v[j], w[i], w[j]};
          const ContactForce cf = HertzMindlin<kFriction, kRolling, kLimitForce>(
              g, kin, materials_.pair(mat[i], mat[j]), dt, update_shear, shear[k]);
          f += cf.force_i;
          t += cf.torque_i;
          pair_force_[k] = cf.force_i;
          pair_torque_j_[k] = cf.torque_j;
          touching[k] = 1;
        }
        for (Index c = cand_start[i]; c < cand_start[i + 1]; ++c) {
          const Index wi = cand[c];
          const Wall& wall = walls_[wi];
          const size_t slot = static_cast<size_t>(i * nw + wi);
          const auto touch = TouchWall(wall, xi, ri);
          if (!touch) {
            if (wall_touching_[slot]) {
              if constexpr (kFriction) wall_shear_[slot].setZero();
              wall_contact_force_[slot].setZero();
              wall_touching_[slot] = 0;
            }
            continue;
          }
          wall_touching_[slot] = 1;
          ContactGeometry g;
          g.normal = touch->normal;
          g.overlap = ri - touch->distance;
          if (g.overlap >= limit_i) deep = 1;
          g.r_eff = ri;
          g.m_eff = m[i];
          g.arm_i = ri - 0.5 * g.overlap;
          g.arm_j = 0.0;
          const ContactKinematics kin{v[i] - wall.velocity, w[i], zero};
          const ContactForce cf = HertzMindlin<kFriction, kRolling, kLimitForce>(
              g, kin, materials_.pair(mat[i], wall.material), dt, update_shear,
              wall_shear_[slot]);
          wall_contact_force_[slot] = cf.force_i;
          block_wall_force_[static_cast<size_t>(blk * nw + wi)] -= cf.force_i;
          f += cf.force_i;
          t += cf.torque_i;
        }
        force[i] = f;
        torque[i] = t;
      }
    }

    // 2. The j side of every pair, gathered per sphere in pair order; gravity.
#pragma omp for schedule(static)
    for (Index s = 0; s < n; ++s) {
      Vec3 f = force[s], t = torque[s];
      for (Index c = col_start[s]; c < col_start[s + 1]; ++c) {
        const Index k = col_pair[c];
        if (!touching[k]) continue;
        f -= pair_force_[k];
        t += pair_torque_j_[k];
      }
      if constexpr (kGravity) f += m[s] * settings_.gravity;
      force[s] = f;
      torque[s] = t;
    }
  }
  for (Index wi = 0; wi < nw; ++wi) {
    Vec3 sum = zero;
    for (Index blk = 0; blk < n_blocks; ++blk) sum += block_wall_force_[blk * nw + wi];
    wall_force_[wi] = sum;
  }
  deep_overlap_ = deep != 0;
}

Status World::FinalIntegrate() {
  const double half = 0.5 * settings_.time_step;
  const Index n = bodies_.size();
  Vec3* v = bodies_.velocity.data();
  Vec3* w = bodies_.angular_velocity.data();
  const Vec3* f = bodies_.force.data();
  const Vec3* t = bodies_.torque.data();
  const double* inv_m = bodies_.inv_mass.data();
  const Vec3* inv_i = bodies_.inv_inertia.data();
  // One test for both guards: the runaway speed and the speed that moves a body more than
  // max_step_travel_ in one step (ReportBlowUp tells them apart).
  const double travel_speed = max_step_travel_ / settings_.time_step;
  const double speed_limit =
      settings_.max_speed > 0.0 ? std::min(settings_.max_speed, travel_speed) : travel_speed;
  const double limit2 = speed_limit * speed_limit;
  int bad = 0;
  if (clumps_) {
    Vec3* l = angular_momentum_.data();
    const Quat* q = bodies_.orientation.data();
#pragma omp parallel for schedule(static) reduction(| : bad) if (n > kParallelThreshold)
    for (Index b = 0; b < n; ++b) {
      v[b] += (half * inv_m[b]) * f[b];
      l[b] += half * t[b];
      w[b] = WorldAngularVelocity(q[b], inv_i[b], l[b]);
      if (!(v[b].squaredNorm() <= limit2) || !std::isfinite(w[b].squaredNorm())) bad = 1;
    }
  } else {
#pragma omp parallel for schedule(static) reduction(| : bad) if (n > kParallelThreshold)
    for (Index b = 0; b < n; ++b) {
      v[b] += (half * inv_m[b]) * f[b];
      w[b] += half * inv_i[b].cwiseProduct(t[b]);
      // Written so that NaN fails the test.
      if (!(v[b].squaredNorm() <= limit2) || !std::isfinite(w[b].squaredNorm())) bad = 1;
    }
  }
  if (deep_overlap_) return ReportDeepOverlap();
  if (bad) return ReportBlowUp();
  for (size_t wi = 0; wi < walls_.size(); ++wi) {
    if (!(walls_[wi].velocity.norm() <= travel_speed)) {
      std::ostringstream os;
      os << "wall '" << walls_[wi].name << "' moves " << walls_[wi].velocity.norm() * settings_.time_step
         << " m per step at step " << step_ << ", more than half the smallest sphere radius ("
         << max_step_travel_ << " m): spheres could pass through it between two force "
            "computations; lower its speed or the time step";
      return {StatusCode::kFailedPrecondition, os.str()};
    }
  }
  return Status::Ok();
}

Status World::Step() {
  InitialIntegrate();
  UpdateNeighbors();
  ComputeForces();
  return FinalIntegrate();
}

Status World::ReportBlowUp() const {
  const double limit = settings_.max_speed;
  const double dt = settings_.time_step;
  for (Index b = 0; b < bodies_.size(); ++b) {
    const double speed = bodies_.velocity[b].norm();
    const bool finite = std::isfinite(speed) && bodies_.position[b].allFinite() &&
                        bodies_.angular_velocity[b].allFinite();
    const bool too_far = finite && speed * dt > max_step_travel_;
    if (finite && !too_far && (limit <= 0.0 || speed <= limit)) continue;
    std::ostringstream os;
    os << "numerical blow-up at step " << step_ << " (t = " << time_ << " s): body " << b;
    if (!finite) {
      os << " has a non-finite position or velocity";
    } else if (too_far && (limit <= 0.0 || speed <= limit)) {
      os << " moves " << speed * dt << " m per step at " << speed
         << " m/s, more than half the smallest sphere radius (" << max_step_travel_
         << " m): contacts would be missed between two force computations";
    } else {
      os << " reached speed " << speed << " m/s, above the limit " << limit << " m/s";
    }
    os << "; reduce the time step (now " << settings_.time_step
       << " s) or check for overlapping initial positions";
    return {StatusCode::kFailedPrecondition, os.str()};
  }
  return Internal("blow-up flagged but no offending body found");
}

Status World::ReportDeepOverlap() const {
  const Vec3* x = sphere_positions();
  const double* rad = members_.radius.data();
  const double* limit = overlap_limits();
  std::ostringstream os;
  os << "contact not resolved at step " << step_ << " (t = " << time_ << " s): ";
  bool found = false;
  for (Index k = 0; k < neighbors_.pair_count() && !found; ++k) {
    const Index i = neighbors_.first()[k], j = neighbors_.partner()[k];
    const double overlap = rad[i] + rad[j] - (x[i] - x[j]).norm();
    const double lim = std::min(limit[i], limit[j]);
    if (!(overlap < lim)) {
      os << "spheres " << i << " and " << j << " (bodies " << members_.body[i] << " and "
         << members_.body[j] << ") overlap by " << overlap << " m, at least the smaller radius "
         << lim << " m";
      found = true;
    }
  }
  for (Index s = 0; s < members_.size() && !found; ++s) {
    for (Index c = wall_candidate_start_[s]; c < wall_candidate_start_[s + 1] && !found; ++c) {
      const Wall& wall = walls_[wall_candidates_[c]];
      const auto touch = TouchWall(wall, x[s], rad[s]);
      if (!touch || rad[s] - touch->distance < limit[s]) continue;
      os << "sphere " << s << " (body " << members_.body[s] << ") overlaps wall '" << wall.name
         << "' by " << rad[s] - touch->distance << " m, at least its radius " << limit[s] << " m";
      found = true;
    }
  }
  if (!found) os << "a contact overlapped by at least the smaller radius";
  os << ". The Hertz contact law needs overlaps much smaller than the radii: the impact is too "
        "fast for the material's stiffness (raise youngs_modulus_pa or lower the speeds) or the "
        "initial positions overlap";
  return {StatusCode::kFailedPrecondition, os.str()};
}

WorldState World::ExportState() const {
  WorldState s;
  s.time = time_;
  s.step = step_;
  s.position = bodies_.position;
  s.velocity = bodies_.velocity;
  s.angular_velocity = bodies_.angular_velocity;
  s.orientation = bodies_.orientation;
  s.angular_momentum = angular_momentum_;
  s.force = bodies_.force;
  s.torque = bodies_.torque;
  for (const Wall& w : walls_) {
    s.wall_point.push_back(w.point);
    s.wall_velocity.push_back(w.velocity);
  }
  const auto& shear = neighbors_.shear();
  for (Index k = 0; k < neighbors_.pair_count(); ++k) {
    if (!pair_touching_[k] || shear[k].squaredNorm() == 0.0) continue;
    s.pair_i.push_back(neighbors_.first()[k]);
    s.pair_j.push_back(neighbors_.partner()[k]);
    s.pair_shear.push_back(shear[k]);
  }
  const Index nw = static_cast<Index>(walls_.size());
  for (Index slot = 0; slot < members_.size() * nw; ++slot) {
    if (!wall_touching_[slot] || wall_shear_[slot].squaredNorm() == 0.0) continue;
    s.wall_sphere.push_back(slot / nw);
    s.wall_index.push_back(slot % nw);
    s.wall_shear.push_back(wall_shear_[slot]);
  }
  return s;
}

Status World::ImportState(const WorldState& s) {
  const size_t n = static_cast<size_t>(bodies_.size());
  if (s.position.size() != n || s.velocity.size() != n || s.angular_velocity.size() != n ||
      s.orientation.size() != n || s.force.size() != n || s.torque.size() != n) {
    return InvalidArgument("state: body count " + std::to_string(s.position.size()) +
                           " does not match the world's " + std::to_string(n));
  }
  if (s.angular_momentum.size() != angular_momentum_.size()) {
    return InvalidArgument("state: angular momentum count does not match the world's bodies");
  }
  if (s.wall_point.size() != walls_.size() || s.wall_velocity.size() != walls_.size()) {
    return InvalidArgument("state: wall count does not match the world's");
  }
  if (s.pair_i.size() != s.pair_j.size() || s.pair_i.size() != s.pair_shear.size() ||
      s.wall_sphere.size() != s.wall_index.size() || s.wall_sphere.size() != s.wall_shear.size()) {
    return InvalidArgument("state: contact history arrays differ in length");
  }
  time_ = s.time;
  step_ = s.step;
  bodies_.position = s.position;
  bodies_.velocity = s.velocity;
  bodies_.angular_velocity = s.angular_velocity;
  bodies_.orientation = s.orientation;
  angular_momentum_ = s.angular_momentum;
  bodies_.force = s.force;
  bodies_.torque = s.torque;
  for (size_t w = 0; w < walls_.size(); ++w) {
    walls_[w].point = s.wall_point[w];
    walls_[w].velocity = s.wall_velocity[w];
  }
  max_displacement2_ = std::numeric_limits<double>::infinity();  // force a rebuild
  neighbors_ = NeighborList();
  if (clumps_) UpdateMembers();
  UpdateNeighbors();
  auto& shear = neighbors_.shear();
  std::fill(shear.begin(), shear.end(), Vec3::Zero());
  const auto& row = neighbors_.row_start();
  const auto& partner = neighbors_.partner();
  for (size_t c = 0; c < s.pair_i.size(); ++c) {
    const Index i = s.pair_i[c], j = s.pair_j[c];
    if (i < 0 || i >= members_.size()) return InvalidArgument("state: contact sphere out of range");
    const auto begin = partner.begin() + row[i], end = partner.begin() + row[i + 1];
    const auto it = std::lower_bound(begin, end, j);
    if (it == end || *it != j) {
      return InvalidArgument("state: contact (" + std::to_string(i) + ", " + std::to_string(j) +
                             ") with history is not a neighbour pair at these positions");
    }
    shear[static_cast<size_t>(it - partner.begin())] = s.pair_shear[c];
  }
  const Index nw = static_cast<Index>(walls_.size());
  std::fill(wall_shear_.begin(), wall_shear_.end(), Vec3::Zero());
  for (size_t c = 0; c < s.wall_sphere.size(); ++c) {
    const Index sphere = s.wall_sphere[c], w = s.wall_index[c];
    if (sphere < 0 || sphere >= members_.size() || w < 0 || w >= nw) {
      return InvalidArgument("state: wall contact out of range");
    }
    wall_shear_[static_cast<size_t>(sphere * nw + w)] = s.wall_shear[c];
    wall_touching_[static_cast<size_t>(sphere * nw + w)] = 1;
  }
  // The forces of the last step are part of the state; the next step computes new ones.
  forces_valid_ = true;
  return Status::Ok();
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

std::vector<ContactRecord> World::Contacts() const {
  std::vector<ContactRecord> out;
  const Vec3* pos = sphere_positions();
  const auto& rad = members_.radius;
  const auto& first = neighbors_.first();
  const auto& partner = neighbors_.partner();
  for (Index k = 0; k < neighbors_.pair_count() && k < static_cast<Index>(pair_force_.size());
       ++k) {
    if (!pair_touching_[k]) continue;
    const Index i = first[k], j = partner[k];
    const Vec3 delta = pos[i] - pos[j];
    const double r = delta.norm();
    const double overlap = rad[i] + rad[j] - r;
    if (overlap <= 0.0) continue;
    ContactRecord c;
    c.i = i;
    c.j = j;
    c.body_i = members_.body[i];
    c.body_j = members_.body[j];
    c.normal = delta / r;
    c.overlap = overlap;
    c.point = pos[j] + (rad[j] - 0.5 * overlap) * c.normal;
    c.normal_force = pair_force_[k].dot(c.normal);
    c.tangential_force = pair_force_[k] - c.normal_force * c.normal;
    out.push_back(c);
  }
  const Index nw = static_cast<Index>(walls_.size());
  for (Index s = 0; s < members_.size(); ++s) {
    for (Index wi = 0; wi < nw; ++wi) {
      const auto touch = TouchWall(walls_[wi], pos[s], rad[s]);
      if (!touch) continue;
      const Vec3& f = wall_contact_force_[static_cast<size_t>(s * nw + wi)];
      ContactRecord c;
      c.i = s;
      c.j = -1 - wi;
      c.body_i = members_.body[s];
      c.body_j = -1;
      c.normal = touch->normal;
      c.overlap = rad[s] - touch->distance;
      c.point = pos[s] - touch->distance * c.normal;
      c.normal_force = f.dot(c.normal);
      c.tangential_force = f - c.normal_force * c.normal;
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace graindem
