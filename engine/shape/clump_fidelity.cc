#include "engine/shape/clump_fidelity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/geometry/aabb.h"
#include "engine/geometry/icosphere.h"
#include "engine/shape/sampled_mass_properties.h"

namespace graindem {
namespace {

// Nearest-point distances by a sweep along x over points sorted by x.
class SortedPoints {
 public:
  explicit SortedPoints(std::vector<Vec3> points) : points_(std::move(points)) {
    std::sort(points_.begin(), points_.end(),
              [](const Vec3& a, const Vec3& b) { return a.x() < b.x(); });
  }
  bool empty() const { return points_.empty(); }
  double Nearest(const Vec3& q) const {
    double best = std::numeric_limits<double>::infinity();
    const auto mid = std::lower_bound(points_.begin(), points_.end(), q.x(),
                                      [](const Vec3& a, double x) { return a.x() < x; });
    for (auto it = mid; it != points_.end(); ++it) {
      const double dx = it->x() - q.x();
      if (dx * dx >= best) break;
      best = std::min(best, (*it - q).squaredNorm());
    }
    for (auto it = mid; it != points_.begin();) {
      --it;
      const double dx = q.x() - it->x();
      if (dx * dx >= best) break;
      best = std::min(best, (*it - q).squaredNorm());
    }
    return std::sqrt(best);
  }

 private:
  std::vector<Vec3> points_;
};

bool InsideAny(const std::vector<Sphere>& spheres, const Vec3& p, int skip = -1) {
  for (int i = 0; i < static_cast<int>(spheres.size()); ++i) {
    if (i == skip) continue;
    const Sphere& s = spheres[static_cast<size_t>(i)];
    if ((p - s.center).squaredNorm() < s.radius * s.radius) return true;
  }
  return false;
}

}  // namespace

ClumpFidelity MeasureClumpFidelity(const ShSurface& surface, const Vec3& body_origin,
                                   const Mat3& body_axes, const std::vector<Sphere>& spheres,
                                   double r_eq, const ClumpFidelityOptions& options) {
  ClumpFidelity out;
  out.measured = true;
  if (spheres.empty() || !(r_eq > 0)) return out;
  // Clump in the source frame.
  std::vector<Sphere> clump;
  clump.reserve(spheres.size());
  out.smallest_radius = std::numeric_limits<double>::infinity();
  for (const Sphere& s : spheres) {
    clump.push_back({body_origin + body_axes * s.center, s.radius});
    out.smallest_radius = std::min(out.smallest_radius, s.radius / r_eq);
  }

  // Grain surface points.
  const TriangleMesh dirs = MakeUnitIcosphere(options.surface_level);
  std::vector<Vec3> grain;
  grain.reserve(dirs.vertices.size());
  Aabb box;
  for (const Vec3& u : dirs.vertices) {
    grain.push_back(surface.Radius(u) * u);
    box.Extend(grain.back());
  }
  for (const Sphere& s : clump) box.Extend(s.center, s.radius);

  // Exposed clump surface points (spiral lattice on each member).
  std::vector<Vec3> exposed;
  const double spacing = options.clump_spacing * r_eq;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < static_cast<int>(clump.size()); ++i) {
    const Sphere& s = clump[static_cast<size_t>(i)];
    const int n = std::max(12, static_cast<int>(std::ceil(4.0 * std::numbers::pi * s.radius *
                                                          s.radius / (spacing * spacing))));
    for (int k = 0; k < n; ++k) {
      const double z = 1.0 - (2.0 * k + 1.0) / n;
      const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double phi = golden * k;
      const Vec3 p = s.center + s.radius * Vec3(rho * std::cos(phi), rho * std::sin(phi), z);
      if (!InsideAny(clump, p, i)) exposed.push_back(p);
    }
  }

  // Grain surface → clump surface.
  const SortedPoints clump_points(exposed);
  double g2c = 0.0;
  for (const Vec3& p : grain) {
    double outside = std::numeric_limits<double>::infinity();
    for (const Sphere& s : clump) outside = std::min(outside, (p - s.center).norm() - s.radius);
    const double d =
        outside >= 0.0 ? outside : (clump_points.empty() ? 0.0 : clump_points.Nearest(p));
    g2c = std::max(g2c, d);
  }
  // Clump surface → grain surface.
  const SortedPoints grain_points(grain);
  double c2g = 0.0;
  for (const Vec3& p : exposed) c2g = std::max(c2g, grain_points.Nearest(p));
  out.grain_to_clump = g2c / r_eq;
  out.clump_to_grain = c2g / r_eq;

  // IoU by randomised quasi-Monte Carlo.
  const int replicas = std::max(2, options.iou_replicas);
  const Vec3 size = box.size();
  double sum = 0.0, sum_sq = 0.0;
  for (int r = 0; r < replicas; ++r) {
    UnitCubeSampler sampler(SamplingMethod::kQuasiMonteCarlo, options.seed, r);
    std::int64_t both = 0, either = 0;
    for (std::int64_t i = 0; i < options.iou_points_per_replica; ++i) {
      const Vec3 p = box.lower + sampler.Next().cwiseProduct(size);
      bool in_clump = false;
      for (const Sphere& s : clump) {
        if ((p - s.center).squaredNorm() <= s.radius * s.radius) {
          in_clump = true;
          break;
        }
      }
      const bool in_grain = surface.Contains(p);
      both += in_clump && in_grain;
      either += in_clump || in_grain;
    }
    const double iou = either > 0 ? static_cast<double>(both) / static_cast<double>(either) : 0.0;
    sum += iou;
    sum_sq += iou * iou;
  }
  out.iou = sum / replicas;
  const double var = std::max(0.0, (sum_sq - replicas * out.iou * out.iou) / (replicas - 1));
  out.iou_standard_error = std::sqrt(var / replicas);
  return out;
}

}  // namespace graindem
