#include "engine/analysis/rose_histogram.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graindem {

RoseHistogram ComputeRoseHistogram(const std::vector<Vec3>& normals,
                                   const std::vector<double>& weights, int bins) {
  RoseHistogram h;
  const auto nb = static_cast<size_t>(std::max(1, bins));
  h.fraction.assign(nb, 0.0);
  h.mean_force.assign(nb, 0.0);
  h.bin_width_deg = 180.0 / static_cast<double>(nb);
  std::vector<double> count(nb, 0.0);
  double total = 0.0;
  for (size_t k = 0; k < normals.size(); ++k) {
    const Vec3& n = normals[k];
    if (std::hypot(n.x(), n.z()) < 1e-12) continue;  // along y: no orientation in the plane
    double theta = std::atan2(n.z(), n.x());
    if (theta < 0.0) theta += std::numbers::pi;
    if (theta >= std::numbers::pi) theta -= std::numbers::pi;
    auto bin = static_cast<size_t>(theta / std::numbers::pi * static_cast<double>(nb));
    bin = std::min(bin, nb - 1);
    count[bin] += 1.0;
    total += 1.0;
    if (!weights.empty()) h.mean_force[bin] += weights[k];
  }
  for (size_t b = 0; b < nb; ++b) {
    if (total > 0.0) h.fraction[b] = count[b] / total;
    if (count[b] > 0.0) h.mean_force[b] /= count[b];
  }
  return h;
}

}  // namespace graindem
