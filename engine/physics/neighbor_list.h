// Verlet list of candidate sphere pairs, built with a uniform cell grid.
//
// A pair (i, j), i < j, of spheres of different bodies is listed when their surfaces are closer
// than `skin`. The list is rebuilt when any sphere has moved more than skin/2 since the last
// build, so no contact can be missed in between. Rows are sorted by j, so the list (and the
// tangential history carried over at each rebuild) does not depend on the thread count.
//
// Plain spheres are binned on a grid of spheres. Clump members (`body` given) go through a
// broad phase on bodies first: each run of consecutive members of one body gets a bounding
// sphere, the bounding spheres are binned, and member pairs are tested only for two bodies whose
// bounding spheres come closer than the skin, and there only between the members of each that
// reach the other's bounding sphere. Members of one body are never paired. The pairs listed are
// exactly those of the sphere grid with pairs of one body excluded (the broad phase only skips
// tests that cannot pass), so the list, its order and the physics do not change.
#pragma once

#include <vector>

#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"

namespace graindem {

class NeighborList {
 public:
  // Rebuilds the list from the current positions, carrying the tangential history of pairs that
  // stay listed. `body` may be null when every sphere is its own body.
  void Build(const Vec3* position, const double* radius, const Index* body, Index n, double skin);

  // Largest squared displacement of any sphere since the last build.
  double MaxDisplacementSquared(const Vec3* position, Index n) const;
  bool built() const { return built_; }
  Index rebuild_count() const { return rebuilds_; }

  Index pair_count() const { return static_cast<Index>(partner_.size()); }
  // Pairs with first sphere i: [row_start[i], row_start[i+1]).
  const std::vector<Index>& row_start() const { return row_start_; }
  const std::vector<Index>& first() const { return first_; }
  const std::vector<Index>& partner() const { return partner_; }
  // Pairs in which sphere s is the second sphere: col_pair[col_start[s] .. col_start[s+1]).
  const std::vector<Index>& col_start() const { return col_start_; }
  const std::vector<Index>& col_pair() const { return col_pair_; }
  // Tangential displacement history of each pair [m].
  std::vector<Vec3>& shear() { return shear_; }
  const std::vector<Vec3>& shear() const { return shear_; }
  const std::vector<Vec3>& reference_position() const { return reference_; }

 private:
  bool built_ = false;
  Index rebuilds_ = 0;
  std::vector<Index> row_start_, first_, partner_, col_start_, col_pair_;
  std::vector<Vec3> shear_;
  std::vector<Vec3> reference_;
  struct Grid {
    Vec3 lo = Vec3::Zero();
    Index nx = 1, ny = 1, nz = 1;
    double inv_cell = 1.0;
    Index CellOf(const Vec3& p) const;
  };
  // Bins n points on a grid of cells of edge ≥ `cell` (grid_, cell_of_, cell_start_,
  // cell_items_; points ascending within a cell).
  void BinPoints(const Vec3* point, Index n, double cell);
  // Calls visit(item) for every binned point in the 27 cells around cell c.
  template <typename Visit>
  void ForEachNear(Index c, Visit&& visit) const;
  // Fill row_start_ (counts per row, then prefix sums) and partner_.
  void ListSpherePairs(const Vec3* position, const double* radius, Index n, double skin);
  void ListMemberPairs(const Vec3* position, const double* radius, const Index* body, Index n,
                       double skin);
  void GatherRows(const std::vector<Index>& chunk_begin, Index n);

  // Scratch kept between builds to avoid reallocation.
  Grid grid_;
  std::vector<Index> cell_of_, cell_start_, cell_items_, old_row_start_, old_partner_;
  std::vector<Index> group_start_;
  std::vector<Vec3> group_centre_;
  std::vector<double> group_radius_;
  std::vector<Vec3> old_shear_;
  std::vector<std::vector<Index>> thread_partners_;
};

}  // namespace graindem
