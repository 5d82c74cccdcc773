// Sphere–wall contacts: which walls each member sphere may touch until the next neighbour
// rebuild (a CSR list, so the force kernel tests a handful of walls per sphere instead of all),
// the tangential history and force of every sphere × wall slot, and the total force on each
// wall. Walls act with the pair law as a surface of infinite radius and mass (walls.h).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/status.h"
#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"
#include "engine/physics/walls.h"
#include "engine/physics/world_state.h"

namespace graindem {

class WallContacts {
 public:
  WallContacts() = default;
  WallContacts(Index spheres, Index walls);

  // Farthest any wall has moved since the last Rebuild [m].
  double MaxWallTravel(const std::vector<Wall>& walls) const;
  // Candidate walls of every sphere: those within `skin` of its surface now. Slots of the others
  // lose their history and force.
  void Rebuild(const std::vector<Wall>& walls, const Vec3* position, const double* radius,
               double skin);

  Index walls() const { return walls_; }
  size_t slot(Index sphere, Index wall) const {
    return static_cast<size_t>(sphere) * static_cast<size_t>(walls_) + static_cast<size_t>(wall);
  }
  // Walls sphere s may touch: candidates()[candidate_start()[s] .. candidate_start()[s + 1]).
  const Index* candidate_start() const { return candidate_start_.data(); }
  const Index* candidates() const { return candidates_.data(); }
  // Per slot: tangential history [m], force on the sphere [N], touching flag.
  Vec3* shear() { return shear_.data(); }
  Vec3* contact_force() { return contact_force_.data(); }
  const Vec3* contact_force() const { return contact_force_.data(); }
  std::uint8_t* touching() { return touching_.data(); }

  // The force kernel sums each wall's force per block of spheres (fixed blocks, so the sum has
  // the same order for any thread count), then FinishWallForces adds the blocks up.
  Vec3* ClearBlockForces(Index blocks);
  void FinishWallForces(Index blocks);
  // Total force each wall received from the spheres in the last force computation [N].
  const std::vector<Vec3>& wall_forces() const { return wall_force_; }

  void ExportHistory(WorldState& state) const;
  Status ImportHistory(const WorldState& state);
  // Records of the sphere–wall contacts touching now (forces of the last computation).
  void AppendRecords(const std::vector<Wall>& walls, const Vec3* position, const double* radius,
                     const Index* body, std::vector<ContactRecord>& out) const;

 private:
  Index spheres_ = 0, walls_ = 0;
  std::vector<Index> candidate_start_, candidates_;
  std::vector<Vec3> reference_;  // wall points at the last rebuild
  std::vector<Vec3> shear_, contact_force_;
  std::vector<std::uint8_t> touching_;
  std::vector<Vec3> block_force_, wall_force_;
};

}  // namespace graindem
