#include "engine/physics/neighbor_list.h"

#include "engine/physics/parallel.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace graindem {

double NeighborList::MaxDisplacementSquared(const Vec3* position, Index n) const {
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n > kParallelThreshold)
  for (Index i = 0; i < n; ++i) worst = std::max(worst, (position[i] - reference_[i]).squaredNorm());
  return worst;
}

void NeighborList::BinPoints(const Vec3* point, Index n, double cell) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = Vec3::Constant(std::numeric_limits<double>::lowest());
  for (Index i = 0; i < n; ++i) {
    lo = lo.cwiseMin(point[i]);
    hi = hi.cwiseMax(point[i]);
  }
  if (n == 0) {
    lo.setZero();
    hi.setZero();
  }
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Zero());
  // Bound the cell count (a sphere far away must not allocate a huge grid).
  const double max_cells = 8.0 * static_cast<double>(n) + 64.0;
  auto cells_for = [&](double h) {
    return (std::floor(extent.x() / h) + 1) * (std::floor(extent.y() / h) + 1) *
           (std::floor(extent.z() / h) + 1);
  };
  while (cells_for(cell) > max_cells) cell *= 1.26;
  grid_.lo = lo;
  grid_.nx = static_cast<Index>(std::floor(extent.x() / cell)) + 1;
  grid_.ny = static_cast<Index>(std::floor(extent.y() / cell)) + 1;
  grid_.nz = static_cast<Index>(std::floor(extent.z() / cell)) + 1;
  grid_.inv_cell = 1.0 / cell;
  const Index n_cells = grid_.nx * grid_.ny * grid_.nz;

  cell_of_.resize(static_cast<size_t>(n));
  cell_start_.assign(static_cast<size_t>(n_cells) + 1, 0);
  for (Index i = 0; i < n; ++i) {
    const Index c = grid_.CellOf(point[i]);
    cell_of_[i] = c;
    ++cell_start_[c + 1];
  }
  for (Index c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(static_cast<size_t>(n));
  std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (Index i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = i;  // ascending i per cell
}

Index NeighborList::Grid::CellOf(const Vec3& p) const {
  auto coord = [&](double v, double l, Index m) {
    return std::min(static_cast<Index>((v - l) * inv_cell), m - 1);
  };
  return (coord(p.z(), lo.z(), nz) * ny + coord(p.y(), lo.y(), ny)) * nx + coord(p.x(), lo.x(), nx);
}

template <typename Visit>
void NeighborList::ForEachNear(Index c, Visit&& visit) const {
  const Index nx = grid_.nx, ny = grid_.ny, nz = grid_.nz;
  const Index cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
  for (Index dz = -1; dz <= 1; ++dz) {
    const Index z = cz + dz;
    if (z < 0 || z >= nz) continue;
    for (Index dy = -1; dy <= 1; ++dy) {
      const Index y = cy + dy;
      if (y < 0 || y >= ny) continue;
      for (Index dx = -1; dx <= 1; ++dx) {
        const Index x = cx + dx;
        if (x < 0 || x >= nx) continue;
        const Index cc = (z * ny + y) * nx + x;
        for (Index k = cell_start_[cc]; k < cell_start_[cc + 1]; ++k) visit(cell_items_[k]);
      }
    }
  }
}

void NeighborList::ListSpherePairs(const Vec3* position, const double* radius, Index n,
                                   double skin) {
  // Grid covering all spheres; cell edge ≥ the largest pair cut-off.
  double r_max = 0.0;
  for (Index i = 0; i < n; ++i) r_max = std::max(r_max, radius[i]);
  BinPoints(position, n, 2.0 * r_max + skin);

  // Rows in contiguous chunks per thread, concatenated in chunk order: independent of threads.
  std::vector<Index> chunk_begin(thread_partners_.size() + 1, n);
#pragma omp parallel if (n > kParallelThreshold)
  {
    const Index t = omp_get_thread_num();
    const Index nt = omp_get_num_threads();
    const Index begin = static_cast<Index>(static_cast<long long>(n) * t / nt);
    const Index end = static_cast<Index>(static_cast<long long>(n) * (t + 1) / nt);
    chunk_begin[t] = begin;
    auto& out = thread_partners_[t];
    out.clear();
    for (Index i = begin; i < end; ++i) {
      const size_t row_begin = out.size();
      ForEachNear(cell_of_[i], [&](Index j) {
        if (j <= i) return;
        const double cut = radius[i] + radius[j] + skin;
        if ((position[i] - position[j]).squaredNorm() < cut * cut) out.push_back(j);
      });
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(row_begin), out.end());
      row_start_[i + 1] = static_cast<Index>(out.size() - row_begin);
    }
  }
  GatherRows(chunk_begin, n);
}

void NeighborList::ListMemberPairs(const Vec3* position, const double* radius, const Index* body,
                                   Index n, double skin) {
  // Groups: runs of consecutive spheres of one body (a clump's members, or a free sphere).
  group_start_.clear();
  for (Index i = 0; i < n; ++i) {
    if (i == 0 || body[i] != body[i - 1]) group_start_.push_back(i);
  }
  const Index ng = static_cast<Index>(group_start_.size());
  group_start_.push_back(n);
  // Bounding sphere of each group: centre the middle of its members' box, radius the farthest
  // member surface from it.
  group_centre_.resize(static_cast<size_t>(ng));
  group_radius_.resize(static_cast<size_t>(ng));
  double r_max = 0.0;
  for (Index g = 0; g < ng; ++g) {
    Vec3 lo = position[group_start_[g]], hi = lo;
    for (Index i = group_start_[g] + 1; i < group_start_[g + 1]; ++i) {
      lo = lo.cwiseMin(position[i]);
      hi = hi.cwiseMax(position[i]);
    }
    const Vec3 c = 0.5 * (lo + hi);
    double reach = 0.0;
    for (Index i = group_start_[g]; i < group_start_[g + 1]; ++i) {
      reach = std::max(reach, (position[i] - c).norm() + radius[i]);
    }
    group_centre_[g] = c;
    group_radius_[g] = reach;
    r_max = std::max(r_max, reach);
  }
  // Broad phase on the bounding spheres: cell edge ≥ the largest pair cut-off of two groups.
  BinPoints(group_centre_.data(), ng, 2.0 * r_max + skin);

  // Rows in contiguous chunks of groups per thread, concatenated in chunk order.
  std::vector<Index> chunk_begin(thread_partners_.size() + 1, n);
#pragma omp parallel if (n > kParallelThreshold)
  {
    const Index t = omp_get_thread_num();
    const Index nt = omp_get_num_threads();
    const Index g_begin = static_cast<Index>(static_cast<long long>(ng) * t / nt);
    const Index g_end = static_cast<Index>(static_cast<long long>(ng) * (t + 1) / nt);
    chunk_begin[t] = group_start_[g_begin];
    auto& out = thread_partners_[t];
    out.clear();
    std::vector<Index> near_groups, near_i, near_j;
    std::vector<std::pair<Index, Index>> found;
    for (Index g = g_begin; g < g_end; ++g) {
      const Vec3 cg = group_centre_[g];
      const double rg = group_radius_[g];
      near_groups.clear();
      ForEachNear(cell_of_[g], [&](Index h) {
        if (h <= g) return;
        const double cut = rg + group_radius_[h] + skin;
        if ((cg - group_centre_[h]).squaredNorm() < cut * cut) near_groups.push_back(h);
      });
      found.clear();
      for (Index h : near_groups) {
        // Member pairs only in the lens where the two bounding spheres overlap: the members of
        // each group that reach the other's bounding sphere.
        const Vec3 ch = group_centre_[h];
        const double rh = group_radius_[h];
        near_j.clear();
        for (Index j = group_start_[h]; j < group_start_[h + 1]; ++j) {
          const double cut = radius[j] + rg + skin;
          if ((position[j] - cg).squaredNorm() < cut * cut) near_j.push_back(j);
        }
        if (near_j.empty()) continue;
        near_i.clear();
        for (Index i = group_start_[g]; i < group_start_[g + 1]; ++i) {
          const double cut = radius[i] + rh + skin;
          if ((position[i] - ch).squaredNorm() < cut * cut) near_i.push_back(i);
        }
        for (Index i : near_i) {
          for (Index j : near_j) {
            if (body[j] == body[i]) continue;  // a body split into several runs
            const double cut = radius[i] + radius[j] + skin;
            if ((position[i] - position[j]).squaredNorm() < cut * cut) found.emplace_back(i, j);
          }
        }
      }
      // Every partner j lies in a later group, so j > i: emit the group's rows sorted by j.
      std::sort(found.begin(), found.end());
      size_t k = 0;
      for (Index i = group_start_[g]; i < group_start_[g + 1]; ++i) {
        const size_t row_begin = k;
        for (; k < found.size() && found[k].first == i; ++k) out.push_back(found[k].second);
        row_start_[i + 1] = static_cast<Index>(k - row_begin);
      }
    }
  }
  GatherRows(chunk_begin, n);
}

void NeighborList::GatherRows(const std::vector<Index>& chunk_begin, Index n) {
  for (Index i = 0; i < n; ++i) row_start_[i + 1] += row_start_[i];
  partner_.resize(static_cast<size_t>(row_start_[n]));
  for (size_t t = 0; t < thread_partners_.size(); ++t) {
    const auto& part = thread_partners_[t];
    if (part.empty()) continue;
    std::copy(part.begin(), part.end(), partner_.begin() + row_start_[chunk_begin[t]]);
  }
  thread_partners_.assign(thread_partners_.size(), {});
}

void NeighborList::Build(const Vec3* position, const double* radius, const Index* body, Index n,
                         double skin) {
  // Keep the previous list to carry tangential history over.
  old_row_start_.swap(row_start_);
  old_partner_.swap(partner_);
  old_shear_.swap(shear_);
  const bool had_list = built_;

  row_start_.assign(static_cast<size_t>(n) + 1, 0);
  thread_partners_.resize(static_cast<size_t>(omp_get_max_threads()));
  if (body == nullptr) {
    ListSpherePairs(position, radius, n, skin);
  } else {
    ListMemberPairs(position, radius, body, n, skin);
  }
  first_.resize(partner_.size());

  // Carry over tangential history by merging each new row with the old one (both sorted).
  shear_.assign(partner_.size(), Vec3::Zero());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index i = 0; i < n; ++i) {
    for (Index k = row_start_[i]; k < row_start_[i + 1]; ++k) first_[k] = i;
    if (!had_list) continue;
    Index o = old_row_start_[i];
    const Index o_end = old_row_start_[i + 1];
    for (Index k = row_start_[i]; k < row_start_[i + 1] && o < o_end; ++k) {
      while (o < o_end && old_partner_[o] < partner_[k]) ++o;
      if (o < o_end && old_partner_[o] == partner_[k]) shear_[k] = old_shear_[o];
    }
  }

  // Transposed index: for each sphere, the pairs in which it is second, in pair order.
  col_start_.assign(static_cast<size_t>(n) + 1, 0);
  for (Index j : partner_) ++col_start_[j + 1];
  for (Index i = 0; i < n; ++i) col_start_[i + 1] += col_start_[i];
  col_pair_.resize(partner_.size());
  {
    std::vector<Index> fill(col_start_.begin(), col_start_.end() - 1);
    for (Index k = 0; k < pair_count(); ++k) col_pair_[fill[partner_[k]]++] = k;
  }

  reference_.assign(position, position + n);
  built_ = true;
  ++rebuilds_;
}

}  // namespace graindem
