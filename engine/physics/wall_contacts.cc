#include "engine/physics/wall_contacts.h"

#include <algorithm>

namespace graindem {

WallContacts::WallContacts(Index spheres, Index walls) : spheres_(spheres), walls_(walls) {
  const size_t slots = static_cast<size_t>(spheres) * static_cast<size_t>(walls);
  shear_.assign(slots, Vec3::Zero());
  contact_force_.assign(slots, Vec3::Zero());
  touching_.assign(slots, 0);
  wall_force_.assign(static_cast<size_t>(walls), Vec3::Zero());
}

double WallContacts::MaxWallTravel(const std::vector<Wall>& walls) const {
  double d = 0.0;
  for (size_t w = 0; w < reference_.size(); ++w) {
    d = std::max(d, (walls[w].point - reference_[w]).norm());
  }
  return d;
}

void WallContacts::Rebuild(const std::vector<Wall>& walls, const Vec3* position,
                           const double* radius, double skin) {
  reference_.resize(walls.size());
  for (size_t w = 0; w < walls.size(); ++w) reference_[w] = walls[w].point;
  candidate_start_.assign(static_cast<size_t>(spheres_) + 1, 0);
  candidates_.clear();
  for (Index s = 0; s < spheres_; ++s) {
    for (Index w = 0; w < walls_; ++w) {
      const size_t k = slot(s, w);
      if (TouchWall(walls[static_cast<size_t>(w)], position[s], radius[s] + skin)) {
        candidates_.push_back(w);
        touching_[k] = 1;
      } else if (touching_[k]) {
        shear_[k].setZero();
        contact_force_[k].setZero();
        touching_[k] = 0;
      }
    }
    candidate_start_[s + 1] = static_cast<Index>(candidates_.size());
  }
}

Vec3* WallContacts::ClearBlockForces(Index blocks) {
  block_force_.assign(static_cast<size_t>(blocks) * static_cast<size_t>(walls_), Vec3::Zero());
  return block_force_.data();
}

void WallContacts::FinishWallForces(Index blocks) {
  for (Index wi = 0; wi < walls_; ++wi) {
    Vec3 sum = Vec3::Zero();
    for (Index blk = 0; blk < blocks; ++blk) sum += block_force_[blk * walls_ + wi];
    wall_force_[wi] = sum;
  }
}

void WallContacts::ExportHistory(WorldState& s) const {
  for (Index sphere = 0; sphere < spheres_; ++sphere) {
    for (Index w = 0; w < walls_; ++w) {
      const size_t k = slot(sphere, w);
      if (!touching_[k] || shear_[k].squaredNorm() == 0.0) continue;
      s.wall_sphere.push_back(sphere);
      s.wall_index.push_back(w);
      s.wall_shear.push_back(shear_[k]);
    }
  }
}

Status WallContacts::ImportHistory(const WorldState& s) {
  std::fill(shear_.begin(), shear_.end(), Vec3::Zero());
  for (size_t c = 0; c < s.wall_sphere.size(); ++c) {
    const Index sphere = s.wall_sphere[c], w = s.wall_index[c];
    if (sphere < 0 || sphere >= spheres_ || w < 0 || w >= walls_) {
      return InvalidArgument("state: wall contact out of range");
    }
    shear_[slot(sphere, w)] = s.wall_shear[c];
    touching_[slot(sphere, w)] = 1;
  }
  return Status::Ok();
}

void WallContacts::AppendRecords(const std::vector<Wall>& walls, const Vec3* position,
                                 const double* radius, const Index* body,
                                 std::vector<ContactRecord>& out) const {
  for (Index s = 0; s < spheres_; ++s) {
    for (Index wi = 0; wi < walls_; ++wi) {
      const auto touch = TouchWall(walls[static_cast<size_t>(wi)], position[s], radius[s]);
      if (!touch) continue;
      const Vec3& f = contact_force_[slot(s, wi)];
      ContactRecord c;
      c.i = s;
      c.j = -1 - wi;
      c.body_i = body[s];
      c.body_j = -1;
      c.normal = touch->normal;
      c.overlap = radius[s] - touch->distance;
      c.point = position[s] - touch->distance * c.normal;
      c.normal_force = f.dot(c.normal);
      c.tangential_force = f - c.normal_force * c.normal;
      out.push_back(c);
    }
  }
}

}  // namespace graindem
