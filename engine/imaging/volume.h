// Voxel volumes of a µCT scan: a regular grid of cubic voxels, x fastest, then y, then z
// (slice after slice). Voxel (i, j, k) covers [i, i+1)·s × [j, j+1)·s × [k, k+1)·s with
// s = voxel_size_m, so its centre is at ((i + ½)s, (j + ½)s, (k + ½)s) in the scan frame.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/geometry/vec.h"

namespace graindem::imaging {

struct Grid {
  std::int64_t nx = 0, ny = 0, nz = 0;
  double voxel_size_m = 0.0;  // edge of a cubic voxel [m]

  std::int64_t size() const { return nx * ny * nz; }
  std::int64_t Index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return x + nx * (y + ny * z);
  }
  bool operator==(const Grid& o) const {
    return nx == o.nx && ny == o.ny && nz == o.nz && voxel_size_m == o.voxel_size_m;
  }
  // Physical position of a voxel centre [m].
  Vec3 Centre(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return {(static_cast<double>(x) + 0.5) * voxel_size_m, (static_cast<double>(y) + 0.5) * voxel_size_m,
            (static_cast<double>(z) + 0.5) * voxel_size_m};
  }
};

template <class T>
struct Volume {
  Grid grid;
  std::vector<T> data;  // grid.size() values, x fastest

  Volume() = default;
  Volume(const Grid& g, T fill) : grid(g), data(static_cast<std::size_t>(g.size()), fill) {}
  T& operator()(std::int64_t x, std::int64_t y, std::int64_t z) {
    return data[static_cast<std::size_t>(grid.Index(x, y, z))];
  }
  T operator()(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return data[static_cast<std::size_t>(grid.Index(x, y, z))];
  }
};

// Grey values as scanned (8-bit scans keep their 0–255 values).
using GreyVolume = Volume<std::uint16_t>;
// 1 = solid (particle), 0 = background (pore space).
using MaskVolume = Volume<std::uint8_t>;
// 0 = background, 1…n = particle labels.
using LabelVolume = Volume<std::int32_t>;

}  // namespace graindem::imaging
