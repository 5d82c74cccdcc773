#include "engine/imaging/filters.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace graindem::imaging {
namespace {

using Index = std::int64_t;

// Neighbour offsets (dx, dy, dz).
struct Offset {
  int dx, dy, dz;
};

std::vector<Offset> Neighbours(Connectivity c) {
  std::vector<Offset> out;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int n = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (n == 0) continue;
        if (c == Connectivity::kFaces6 && n != 1) continue;
        out.push_back({dx, dy, dz});
      }
    }
  }
  return out;
}

// The neighbours that come before a voxel in raster order.
std::vector<Offset> EarlierNeighbours(Connectivity c) {
  std::vector<Offset> out;
  for (const Offset& o : Neighbours(c)) {
    if (o.dz < 0 || (o.dz == 0 && (o.dy < 0 || (o.dy == 0 && o.dx < 0)))) out.push_back(o);
  }
  return out;
}

std::int32_t Find(std::vector<std::int32_t>& parent, std::int32_t a) {
  while (parent[static_cast<std::size_t>(a)] != a) {
    const std::int32_t up = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    parent[static_cast<std::size_t>(a)] = up;
    a = up;
  }
  return a;
}

// Replaces provisional ids by final labels 1…n numbered in raster order of first voxel.
int RenumberInRasterOrder(LabelVolume& labels, std::vector<std::int32_t>& parent) {
  std::vector<std::int32_t> final_label(parent.size(), 0);
  int n = 0;
  for (std::int32_t& l : labels.data) {
    if (l == 0) continue;
    const std::int32_t root = Find(parent, l);
    std::int32_t& f = final_label[static_cast<std::size_t>(root)];
    if (f == 0) f = ++n;
    l = f;
  }
  return n;
}

bool Inside(const Grid& g, Index x, Index y, Index z) {
  return x >= 0 && y >= 0 && z >= 0 && x < g.nx && y < g.ny && z < g.nz;
}

// 1-D lower envelope of parabolas (Felzenszwalb & Huttenlocher 2012) over the finite entries
// of f (kInf marks "no site"); writes squared distances into d.
constexpr std::int64_t kInf = std::numeric_limits<std::int64_t>::max();

void DistanceLine(const std::int64_t* f, Index n, std::int64_t* d, std::vector<Index>& v, std::vector<double>& z) {
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  Index k = -1;
  for (Index q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    const double fq = static_cast<double>(f[q]) + static_cast<double>(q * q);
    double s = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      const Index p = v[static_cast<std::size_t>(k)];
      s = (fq - (static_cast<double>(f[p]) + static_cast<double>(p * p))) / static_cast<double>(2 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
      s = -std::numeric_limits<double>::infinity();
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  Index j = 0;
  for (Index q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < static_cast<double>(q)) ++j;
    const Index p = v[static_cast<std::size_t>(j)];
    d[q] = (q - p) * (q - p) + f[p];
  }
}

}  // namespace

GreyVolume MedianFilter(const GreyVolume& in, int radius) {
  if (radius <= 0) return in;
  GreyVolume out(in.grid, 0);
  const Grid& g = in.grid;
  const Index r = radius;
#pragma omp parallel
  {
    std::vector<std::uint16_t> window;
    window.reserve(static_cast<std::size_t>((2 * r + 1) * (2 * r + 1) * (2 * r + 1)));
#pragma omp for schedule(dynamic, 1)
    for (Index z = 0; z < g.nz; ++z) {
      const Index z0 = std::max<Index>(0, z - r), z1 = std::min<Index>(g.nz - 1, z + r);
      for (Index y = 0; y < g.ny; ++y) {
        const Index y0 = std::max<Index>(0, y - r), y1 = std::min<Index>(g.ny - 1, y + r);
        for (Index x = 0; x < g.nx; ++x) {
          const Index x0 = std::max<Index>(0, x - r), x1 = std::min<Index>(g.nx - 1, x + r);
          window.clear();
          for (Index zz = z0; zz <= z1; ++zz) {
            for (Index yy = y0; yy <= y1; ++yy) {
              const std::uint16_t* row = in.data.data() + g.Index(0, yy, zz);
              window.insert(window.end(), row + x0, row + x1 + 1);
            }
          }
          auto mid = window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2);
          std::nth_element(window.begin(), mid, window.end());
          out(x, y, z) = *mid;
        }
      }
    }
  }
  return out;
}

StatusOr<std::uint16_t> OtsuLevel(const GreyVolume& in) {
  std::vector<double> histogram(65536, 0.0);
  for (const std::uint16_t v : in.data) histogram[v] += 1.0;
  int lo = 0, hi = 65535;
  while (lo < 65536 && histogram[static_cast<std::size_t>(lo)] == 0.0) ++lo;
  while (hi >= 0 && histogram[static_cast<std::size_t>(hi)] == 0.0) --hi;
  if (lo >= hi) {
    return FailedPrecondition("Otsu threshold: the volume holds a single grey value (" +
                              std::to_string(std::max(lo, 0)) + "), there is nothing to separate");
  }
  double total = 0.0, total_sum = 0.0;
  for (int v = lo; v <= hi; ++v) {
    total += histogram[static_cast<std::size_t>(v)];
    total_sum += v * histogram[static_cast<std::size_t>(v)];
  }
  double w0 = 0.0, sum0 = 0.0, best = -1.0;
  int best_t = lo + 1;
  for (int t = lo + 1; t <= hi; ++t) {  // lower class {v < t}
    w0 += histogram[static_cast<std::size_t>(t - 1)];
    sum0 += (t - 1) * histogram[static_cast<std::size_t>(t - 1)];
    const double w1 = total - w0;
    if (w0 == 0.0 || w1 == 0.0) continue;
    const double mu0 = sum0 / w0, mu1 = (total_sum - sum0) / w1;
    const double between = w0 * w1 * (mu0 - mu1) * (mu0 - mu1);
    if (between > best) {
      best = between;
      best_t = t;
    }
  }
  return static_cast<std::uint16_t>(best_t);
}

MaskVolume Threshold(const GreyVolume& in, std::uint16_t level) {
  MaskVolume out(in.grid, 0);
  const std::size_t n = in.data.size();
#pragma omp parallel for
  for (std::size_t i = 0; i < n; ++i) out.data[i] = in.data[i] >= level ? 1 : 0;
  return out;
}

int LabelComponents(const MaskVolume& mask, Connectivity connectivity, LabelVolume& labels) {
  const Grid& g = mask.grid;
  labels = LabelVolume(g, 0);
  const std::vector<Offset> earlier = EarlierNeighbours(connectivity);
  std::vector<std::int32_t> parent{0};
  for (Index z = 0; z < g.nz; ++z) {
    for (Index y = 0; y < g.ny; ++y) {
      for (Index x = 0; x < g.nx; ++x) {
        if (!mask(x, y, z)) continue;
        std::int32_t label = 0;
        for (const Offset& o : earlier) {
          const Index xx = x + o.dx, yy = y + o.dy, zz = z + o.dz;
          if (!Inside(g, xx, yy, zz)) continue;
          const std::int32_t l = labels(xx, yy, zz);
          if (l == 0) continue;
          if (label == 0) {
            label = Find(parent, l);
          } else {
            const std::int32_t a = Find(parent, l);
            if (a != label) {
              const std::int32_t lo = std::min(a, label), hi = std::max(a, label);
              parent[static_cast<std::size_t>(hi)] = lo;
              label = lo;
            }
          }
        }
        if (label == 0) {
          label = static_cast<std::int32_t>(parent.size());
          parent.push_back(label);
        }
        labels(x, y, z) = label;
      }
    }
  }
  return RenumberInRasterOrder(labels, parent);
}

std::int64_t FillCavities(MaskVolume& mask) {
  const Grid& g = mask.grid;
  MaskVolume background(g, 0);
  for (std::size_t i = 0; i < mask.data.size(); ++i) background.data[i] = mask.data[i] ? 0 : 1;
  LabelVolume labels;
  const int n = LabelComponents(background, Connectivity::kFaces6, labels);
  std::vector<char> open(static_cast<std::size_t>(n) + 1, 0);
  for (Index z = 0; z < g.nz; ++z) {
    for (Index y = 0; y < g.ny; ++y) {
      for (Index x = 0; x < g.nx; ++x) {
        if (x == 0 || y == 0 || z == 0 || x == g.nx - 1 || y == g.ny - 1 || z == g.nz - 1) {
          open[static_cast<std::size_t>(labels(x, y, z))] = 1;
        }
      }
    }
  }
  std::int64_t filled = 0;
  for (std::size_t i = 0; i < mask.data.size(); ++i) {
    const std::int32_t l = labels.data[i];
    if (l != 0 && !open[static_cast<std::size_t>(l)]) {
      mask.data[i] = 1;
      ++filled;
    }
  }
  return filled;
}

Volume<std::uint32_t> SquaredDistanceTransform(const MaskVolume& mask) {
  const Grid& g = mask.grid;
  std::vector<std::int64_t> f(static_cast<std::size_t>(g.size()));
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = mask.data[i] ? kInf : 0;
  // One pass along each axis: lines of `n` values `stride` apart, starting at `starts`.
  auto pass = [&](Index n, Index stride, Index lines, auto start_of) {
#pragma omp parallel
    {
      std::vector<std::int64_t> line(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
      std::vector<Index> v;
      std::vector<double> zz;
#pragma omp for schedule(static)
      for (Index l = 0; l < lines; ++l) {
        const Index s = start_of(l);
        for (Index i = 0; i < n; ++i) line[static_cast<std::size_t>(i)] = f[static_cast<std::size_t>(s + i * stride)];
        DistanceLine(line.data(), n, out.data(), v, zz);
        for (Index i = 0; i < n; ++i) f[static_cast<std::size_t>(s + i * stride)] = out[static_cast<std::size_t>(i)];
      }
    }
  };
  pass(g.nx, 1, g.ny * g.nz, [&](Index l) { return l * g.nx; });
  pass(g.ny, g.nx, g.nx * g.nz, [&](Index l) { return (l % g.nx) + (l / g.nx) * g.nx * g.ny; });
  pass(g.nz, g.nx * g.ny, g.nx * g.ny, [&](Index l) { return l; });
  Volume<std::uint32_t> out(g, 0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    out.data[i] = f[i] == kInf ? kNoBackground
                               : static_cast<std::uint32_t>(std::min<std::int64_t>(f[i], kNoBackground - 1));
  }
  return out;
}

int Watershed(const MaskVolume& mask, const Volume<std::uint32_t>& squared_distance, double h_voxels,
              LabelVolume& labels) {
  const Grid& g = mask.grid;
  std::uint32_t max_d = 0;
  for (std::size_t i = 0; i < mask.data.size(); ++i) {
    if (mask.data[i]) max_d = std::max(max_d, squared_distance.data[i]);
  }
  if (max_d == kNoBackground) return LabelComponents(mask, Connectivity::kFull26, labels);
  // Counting sort of the solid voxels by decreasing squared distance (raster order within a level).
  std::vector<Index> start(static_cast<std::size_t>(max_d) + 2, 0);
  for (std::size_t i = 0; i < mask.data.size(); ++i) {
    if (mask.data[i]) ++start[static_cast<std::size_t>(max_d - squared_distance.data[i]) + 1];
  }
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  std::vector<Index> order(static_cast<std::size_t>(start.back()));
  for (std::size_t i = 0; i < mask.data.size(); ++i) {
    if (mask.data[i]) order[static_cast<std::size_t>(start[static_cast<std::size_t>(max_d - squared_distance.data[i])]++)] = static_cast<Index>(i);
  }
  labels = LabelVolume(g, 0);
  std::vector<std::int32_t> parent{0};
  std::vector<double> peak{0.0};  // distance [voxels] of each basin's highest voxel
  const std::vector<Offset> all = Neighbours(Connectivity::kFull26);
  std::vector<std::int32_t> roots;
  for (const Index i : order) {
    const Index x = i % g.nx, y = (i / g.nx) % g.ny, z = i / (g.nx * g.ny);
    const double level = std::sqrt(static_cast<double>(squared_distance.data[static_cast<std::size_t>(i)]));
    roots.clear();
    std::int32_t steepest = 0;  // label of the neighbour of greatest distance (the flood came from there)
    std::uint32_t steepest_d = 0;
    for (const Offset& o : all) {
      const Index xx = x + o.dx, yy = y + o.dy, zz = z + o.dz;
      if (!Inside(g, xx, yy, zz)) continue;
      const Index j = g.Index(xx, yy, zz);
      const std::int32_t l = labels.data[static_cast<std::size_t>(j)];
      if (l == 0) continue;
      const std::int32_t r = Find(parent, l);
      if (std::find(roots.begin(), roots.end(), r) == roots.end()) roots.push_back(r);
      const std::uint32_t dj = squared_distance.data[static_cast<std::size_t>(j)];
      if (steepest == 0 || dj > steepest_d) {
        steepest = l;
        steepest_d = dj;
      }
    }
    if (roots.empty()) {
      const auto id = static_cast<std::int32_t>(parent.size());
      parent.push_back(id);
      peak.push_back(level);
      labels.data[static_cast<std::size_t>(i)] = id;
      continue;
    }
    // Basins meeting here: each one whose peak stands less than h above this level merges into
    // the highest (a peak's dynamic is measured against a higher one).
    std::sort(roots.begin(), roots.end(), [&](std::int32_t a, std::int32_t b) {
      const double pa = peak[static_cast<std::size_t>(a)], pb = peak[static_cast<std::size_t>(b)];
      return pa != pb ? pa > pb : a < b;
    });
    const std::int32_t highest = roots.front();
    for (std::size_t k = 1; k < roots.size(); ++k) {
      const std::int32_t r = roots[k];
      if (peak[static_cast<std::size_t>(r)] - level < h_voxels) parent[static_cast<std::size_t>(r)] = highest;
    }
    labels.data[static_cast<std::size_t>(i)] = Find(parent, steepest);
  }
  return RenumberInRasterOrder(labels, parent);
}

std::vector<LabelStatistics> ComputeLabelStatistics(const LabelVolume& labels, int n) {
  const Grid& g = labels.grid;
  std::vector<LabelStatistics> stats(static_cast<std::size_t>(n) + 1);
  std::vector<Vec3> sum(static_cast<std::size_t>(n) + 1, Vec3::Zero());
  for (Index z = 0; z < g.nz; ++z) {
    for (Index y = 0; y < g.ny; ++y) {
      for (Index x = 0; x < g.nx; ++x) {
        const std::int32_t l = labels(x, y, z);
        if (l <= 0 || l > n) continue;
        LabelStatistics& s = stats[static_cast<std::size_t>(l)];
        const Index p[3] = {x, y, z};
        if (s.voxels == 0) {
          for (int a = 0; a < 3; ++a) s.min[a] = s.max[a] = p[a];
        }
        for (int a = 0; a < 3; ++a) {
          s.min[a] = std::min(s.min[a], p[a]);
          s.max[a] = std::max(s.max[a], p[a]);
        }
        ++s.voxels;
        if (x == 0 || y == 0 || z == 0 || x == g.nx - 1 || y == g.ny - 1 || z == g.nz - 1) s.touches_border = true;
        sum[static_cast<std::size_t>(l)] += g.Centre(x, y, z);
      }
    }
  }
  for (std::size_t l = 1; l < stats.size(); ++l) {
    if (stats[l].voxels > 0) stats[l].centroid = sum[l] / static_cast<double>(stats[l].voxels);
  }
  return stats;
}

RemovalReport RemoveBorderAndSmall(LabelVolume& labels, std::vector<LabelStatistics>& stats,
                                   std::int64_t min_voxels, bool remove_border) {
  RemovalReport report;
  std::vector<std::int32_t> map(stats.size(), 0);
  std::vector<LabelStatistics> kept(1);
  for (std::size_t l = 1; l < stats.size(); ++l) {
    if (remove_border && stats[l].touches_border) {
      ++report.border;
    } else if (stats[l].voxels < min_voxels) {
      ++report.too_small;
    } else {
      map[l] = static_cast<std::int32_t>(kept.size());
      kept.push_back(stats[l]);
    }
  }
  for (std::int32_t& l : labels.data) {
    if (l > 0) l = map[static_cast<std::size_t>(l)];
  }
  report.kept = static_cast<int>(kept.size()) - 1;
  stats = std::move(kept);
  return report;
}

}  // namespace graindem::imaging
