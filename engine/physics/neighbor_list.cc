#include "engine/physics/neighbor_list.h"

#include "engine/physics/parallel.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace graindem {

double NeighborList::MaxDisplacementSquared(const Vec3* position, Index n) const {
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n > kParallelThreshold)
  for (Index i = 0; i < n; ++i) worst = std::max(worst, (position[i] - reference_[i]).squaredNorm());
  return worst;
}

void NeighborList::Build(const Vec3* position, const double* radius, const Index* body, Index n,
                         double skin) {
  // Keep the previous list to carry tangential history over.
  old_row_start_.swap(row_start_);
  old_partner_.swap(partner_);
  old_shear_.swap(shear_);
  const bool had_list = built_;

  // Grid covering all spheres; cell edge ≥ the largest pair cut-off.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = Vec3::Constant(std::numeric_limits<double>::lowest());
  double r_max = 0.0;
  for (Index i = 0; i < n; ++i) {
    lo = lo.cwiseMin(position[i]);
    hi = hi.cwiseMax(position[i]);
    r_max = std::max(r_max, radius[i]);
  }
  double cell = 2.0 * r_max + skin;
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
  const Index nx = static_cast<Index>(std::floor(extent.x() / cell)) + 1;
  const Index ny = static_cast<Index>(std::floor(extent.y() / cell)) + 1;
  const Index nz = static_cast<Index>(std::floor(extent.z() / cell)) + 1;
  const Index n_cells = nx * ny * nz;
  const double inv_cell = 1.0 / cell;
  auto coord = [&](double v, double l, Index m) {
    return std::min(static_cast<Index>((v - l) * inv_cell), m - 1);
  };

  cell_of_.resize(static_cast<size_t>(n));
  cell_start_.assign(static_cast<size_t>(n_cells) + 1, 0);
  for (Index i = 0; i < n; ++i) {
    const Vec3& p = position[i];
    const Index c = (coord(p.z(), lo.z(), nz) * ny + coord(p.y(), lo.y(), ny)) * nx +
                    coord(p.x(), lo.x(), nx);
    cell_of_[i] = c;
    ++cell_start_[c + 1];
  }
  for (Index c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(static_cast<size_t>(n));
  {
    std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (Index i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = i;  // ascending i per cell
  }

  // Rows in contiguous chunks per thread, concatenated in chunk order: independent of threads.
  row_start_.assign(static_cast<size_t>(n) + 1, 0);
  thread_partners_.resize(static_cast<size_t>(omp_get_max_threads()));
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
      const Index c = cell_of_[i];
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
            for (Index k = cell_start_[cc]; k < cell_start_[cc + 1]; ++k) {
              const Index j = cell_items_[k];
              if (j <= i) continue;
              if (body != nullptr && body[j] == body[i]) continue;
              const double cut = radius[i] + radius[j] + skin;
              if ((position[i] - position[j]).squaredNorm() < cut * cut) out.push_back(j);
            }
          }
        }
      }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(row_begin), out.end());
      row_start_[i + 1] = static_cast<Index>(out.size() - row_begin);
    }
  }
  for (Index i = 0; i < n; ++i) row_start_[i + 1] += row_start_[i];
  partner_.resize(static_cast<size_t>(row_start_[n]));
  first_.resize(partner_.size());
  for (size_t t = 0; t < thread_partners_.size(); ++t) {
    const auto& part = thread_partners_[t];
    if (part.empty()) continue;
    std::copy(part.begin(), part.end(), partner_.begin() + row_start_[chunk_begin[t]]);
  }
  thread_partners_.assign(thread_partners_.size(), {});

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
