// World's checkpoint export/import and its contact records (world_state.h).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

#include "engine/core/fnv1a.h"
#include "engine/physics/world.h"

namespace graindem {

std::uint64_t World::BodiesDigest() const {
  Fnv1a h;
  const auto add = [&h](const Vec3& v) {
    for (int k = 0; k < 3; ++k) h.Add(v[k]);
  };
  for (Index b = 0; b < bodies_.size(); ++b) {
    h.Add(bodies_.mass[b]);
    add(bodies_.inertia[b]);
    h.Add(bodies_.first_member[b + 1]);
  }
  for (Index m = 0; m < members_.size(); ++m) {
    h.Add(members_.radius[m]);
    add(members_.offset[m]);
  }
  return h.value();
}

WorldState World::ExportState() const {
  WorldState s;
  s.bodies_digest = BodiesDigest();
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
    if (!pairs_.touching[k] || shear[k].squaredNorm() == 0.0) continue;
    s.pair_i.push_back(neighbors_.first()[k]);
    s.pair_j.push_back(neighbors_.partner()[k]);
    s.pair_shear.push_back(shear[k]);
  }
  wall_contacts_.ExportHistory(s);
  return s;
}

Status World::ImportState(const WorldState& s) {
  const size_t n = static_cast<size_t>(bodies_.size());
  if (s.position.size() != n || s.velocity.size() != n || s.angular_velocity.size() != n ||
      s.orientation.size() != n || s.force.size() != n || s.torque.size() != n) {
    return InvalidArgument("state: body count " + std::to_string(s.position.size()) +
                           " does not match the world's " + std::to_string(n));
  }
  if (s.bodies_digest != BodiesDigest()) {
    return InvalidArgument(
        "state: of other bodies (their masses, members or radii differ in make-up or order "
        "from this world's): it was exported for another sample");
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
  if (clumps_) max_displacement2_ = clump_members_.Update(bodies_, members_, false);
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
  if (Status st = wall_contacts_.ImportHistory(s); !st.ok()) return st;
  // The forces of the last step are part of the state; the next step computes new ones.
  forces_valid_ = true;
  return Status::Ok();
}

std::vector<ContactRecord> World::Contacts() const {
  std::vector<ContactRecord> out;
  const Vec3* pos = sphere_positions();
  const auto& rad = members_.radius;
  const auto& first = neighbors_.first();
  const auto& partner = neighbors_.partner();
  for (Index k = 0; k < neighbors_.pair_count() && k < static_cast<Index>(pairs_.force.size());
       ++k) {
    if (!pairs_.touching[k]) continue;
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
    c.normal_force = pairs_.force[k].dot(c.normal);
    c.tangential_force = pairs_.force[k] - c.normal_force * c.normal;
    out.push_back(c);
  }
  wall_contacts_.AppendRecords(walls_, pos, rad.data(), members_.body.data(), out);
  return out;
}

}  // namespace graindem
