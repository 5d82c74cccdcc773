#include "engine/physics/clump_members.h"

#include <algorithm>
#include <limits>

#include "engine/physics/parallel.h"

namespace graindem {

ClumpMembers::ClumpMembers(const Bodies& bodies, const MemberSpheres& members) {
  const size_t nm = static_cast<size_t>(members.size());
  position_.resize(nm);
  arm_.resize(nm);
  placed_velocity_.resize(static_cast<size_t>(bodies.size()));
  placed_omega_.resize(static_cast<size_t>(bodies.size()));
  force_.assign(nm, Vec3::Zero());
  torque_.assign(nm, Vec3::Zero());
  touched_.assign(nm, 0);
  body_mass_.resize(nm);
  for (size_t m = 0; m < nm; ++m) body_mass_[m] = bodies.mass[members.body[m]];
  overlap_limit_.assign(nm, 0.0);
  reach_.assign(static_cast<size_t>(bodies.size()), 0.0);
  for (Index b = 0; b < bodies.size(); ++b) {
    double largest = 0.0;
    for (Index m = bodies.first_member[b]; m < bodies.first_member[b + 1]; ++m) {
      largest = std::max(largest, members.radius[m]);
      reach_[b] = std::max(reach_[b], members.offset[m].norm());
    }
    for (Index m = bodies.first_member[b]; m < bodies.first_member[b + 1]; ++m) {
      overlap_limit_[m] = largest;
    }
  }
}

void ClumpMembers::Place(const Bodies& bodies, const MemberSpheres& members, Index b,
                         Index m_begin, Index m_end, const Index* subset) const {
  const Mat3 rot = bodies.orientation[b].toRotationMatrix();  // once per body, not member
  const Vec3 xb = bodies.position[b];
  placed_velocity_[b] = bodies.velocity[b];
  placed_omega_[b] = bodies.angular_velocity[b];
  // Scalar components in registers (the same operations in the same order as rot * offset):
  // the loop is the member pass of every step.
  const double r00 = rot(0, 0), r01 = rot(0, 1), r02 = rot(0, 2), r10 = rot(1, 0),
               r11 = rot(1, 1), r12 = rot(1, 2), r20 = rot(2, 0), r21 = rot(2, 1),
               r22 = rot(2, 2);
  const Vec3* offset = members.offset.data();
  Vec3* position = position_.data();
  Vec3* arm = arm_.data();
  for (Index q = m_begin; q < m_end; ++q) {
    const Index m = subset != nullptr ? subset[q] : q;
    const double ox = offset[m].x(), oy = offset[m].y(), oz = offset[m].z();
    const double ax = r00 * ox + r01 * oy + r02 * oz;
    const double ay = r10 * ox + r11 * oy + r12 * oz;
    const double az = r20 * ox + r21 * oy + r22 * oz;
    position[m] = Vec3(xb.x() + ax, xb.y() + ay, xb.z() + az);
    arm[m] = Vec3(ax, ay, az);
  }
}

double ClumpMembers::Update(const Bodies& bodies, const MemberSpheres& members,
                            bool has_reference) {
  const Index n = bodies.size();
  const bool subset = has_active_;
  partial_ = subset;
  double worst = 0.0;
  // One run of bodies per thread, weighted by the members each places (with the active subset,
  // anything from none to all of a body's; ThreadShare keeps each thread on the same bodies, so
  // the kernel that reads the members next finds them where it left them). The largest move (a
  // max) is the same in any order.
#pragma omp parallel reduction(max : worst) if (n > kParallelThreshold)
  {
    const Index* start = subset ? body_active_start_.data() : bodies.first_member.data();
    const auto [b_first, b_last] =
        ThreadShare(n, [start](Index b) -> std::int64_t { return 1 + start[b + 1] - start[b]; });
    for (Index b = b_first; b < b_last; ++b) {
      if (subset) {
        Place(bodies, members, b, body_active_start_[b], body_active_start_[b + 1],
              active_.data());
      } else {
        Place(bodies, members, b, bodies.first_member[b], bodies.first_member[b + 1], nullptr);
      }
      if (has_reference) {
        // Largest move of a point at unit distance from the centre: |R − R0| = 2 sin(θ/2), θ
        // the angle of q0⁻¹ q.
        const Quat dq = reference_orientation_[b].conjugate() * bodies.orientation[b];
        const double chord = 2.0 * dq.vec().norm() / dq.norm();
        const double d = (bodies.position[b] - reference_position_[b]).norm() + chord * reach_[b];
        worst = std::max(worst, d * d);
      }
    }
  }
  return has_reference ? worst : std::numeric_limits<double>::infinity();
}

void ClumpMembers::Complete(const Bodies& bodies, const MemberSpheres& members) const {
  if (!partial_) return;
  const Index n = bodies.size();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    Place(bodies, members, b, bodies.first_member[b], bodies.first_member[b + 1], nullptr);
  }
  partial_ = false;
}

void ClumpMembers::SetActive(const Bodies& bodies, const NeighborList& neighbors,
                             const WallContacts& walls, Index block) {
  const Index nm = static_cast<Index>(position_.size());
  const Index* row = neighbors.row_start().data();
  const Index* col = neighbors.col_start().data();
  const Index* wall = walls.candidate_start();
  active_.clear();
  for (Index m = 0; m < nm; ++m) {
    if (row[m + 1] > row[m] || col[m + 1] > col[m] || wall[m + 1] > wall[m]) {
      active_.push_back(m);
    }
  }
  const Index nb = bodies.size();
  body_active_start_.assign(static_cast<size_t>(nb) + 1, 0);
  block_active_start_.assign(static_cast<size_t>((nm + block - 1) / block) + 1, 0);
  // Both are ascending cuts of the ascending active list.
  Index q = 0;
  for (Index b = 0; b <= nb; ++b) {
    const Index first = b < nb ? bodies.first_member[b] : nm;
    while (q < active_count() && active_[q] < first) ++q;
    body_active_start_[b] = q;
  }
  q = 0;
  for (size_t blk = 0; blk < block_active_start_.size(); ++blk) {
    const Index first = std::min(nm, static_cast<Index>(blk) * block);
    while (q < active_count() && active_[q] < first) ++q;
    block_active_start_[blk] = q;
  }
  has_active_ = true;
}

void ClumpMembers::SetReference(const Bodies& bodies) {
  reference_position_.assign(bodies.position.begin(), bodies.position.end());
  reference_orientation_.assign(bodies.orientation.begin(), bodies.orientation.end());
}

void ClumpMembers::ReduceForces(Bodies& bodies, const Vec3& gravity) const {
  const Index n = bodies.size();
  const bool weight = gravity.squaredNorm() > 0.0;
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    const Index q_begin = has_active_ ? body_active_start_[b] : bodies.first_member[b];
    const Index q_end = has_active_ ? body_active_start_[b + 1] : bodies.first_member[b + 1];
    for (Index q = q_begin; q < q_end; ++q) {
      const Index m = has_active_ ? active_[q] : q;
      f += force_[m];
      t += (position_[m] - bodies.position[b]).cross(force_[m]) + torque_[m];
    }
    if (weight) f += bodies.mass[b] * gravity;
    bodies.force[b] = f;
    bodies.torque[b] = t;
  }
}

}  // namespace graindem
