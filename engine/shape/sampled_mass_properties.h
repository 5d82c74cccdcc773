// Mass properties of any solid with an inside test, by sampling its bounding box.
//
// Monte Carlo, as the paper (§3.2, eqs. 4–7): N uniform random points in the box, n inside;
//   V = (n/N) V_box (eq. 4), x̄ = mean of the inside points (eq. 5), and each inside point
//   carries mass m/n for the moments and products of inertia (eqs. 6, 7). Error ∝ N^{−1/2}.
// Quasi-Monte Carlo: the same estimators on a Sobol sequence, randomised by an independent
//   random shift per replica (Cranley–Patterson rotation) so that the replicas give an honest
//   error estimate; for the indicator of a smooth solid the error falls roughly like N^{−2/3}
//   to N^{−1}, so a given accuracy needs far fewer points.
// Both report the standard error of every quantity from the spread of R independent
// replicas: σ(q̄) = sd(q_1..q_R)/√R. The pooled estimate uses all R·N points.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "engine/geometry/aabb.h"
#include "engine/geometry/mass_properties.h"
#include "engine/shape/sobol_sequence.h"

namespace graindem {

enum class SamplingMethod { kMonteCarlo, kQuasiMonteCarlo };

const char* SamplingMethodName(SamplingMethod method);

struct SamplingOptions {
  SamplingMethod method = SamplingMethod::kQuasiMonteCarlo;
  std::int64_t points_per_replica = 1 << 14;
  int replicas = 16;
  std::uint64_t seed = 1;
};

struct SampledMassProperties {
  MassProperties estimate;      // pooled over all replicas
  PrincipalFrame principal;     // of estimate.inertia
  double volume_error = 0.0;    // standard error [m³]
  double centroid_error = 0.0;  // standard error of |x̄| components, largest of three [m]
  Vec3 principal_moment_error = Vec3::Zero();  // standard errors [m⁵]
  std::int64_t points = 0;      // total sample points
  std::int64_t inside = 0;      // of which inside
  int replicas = 0;
  std::uint64_t seed = 0;
  SamplingMethod method = SamplingMethod::kQuasiMonteCarlo;
};

// Generator of points in the unit cube for one replica.
class UnitCubeSampler {
 public:
  UnitCubeSampler(SamplingMethod method, std::uint64_t seed, int replica);
  Vec3 Next();

 private:
  SamplingMethod method_;
  std::mt19937_64 random_;
  SobolSequence3 sobol_;
  Vec3 shift_ = Vec3::Zero();
};

// Combines per-replica moment sums into the pooled estimate and its errors. Exposed so the
// estimator is testable apart from the sampling.
SampledMassProperties CombineReplicas(const std::vector<VolumeMoments>& replica_moments,
                                      const std::vector<std::int64_t>& replica_inside,
                                      std::int64_t points_per_replica, SamplingMethod method);

// `inside(x)` must be a pure function; it is called points_per_replica × replicas times.
template <class Inside>
SampledMassProperties SampleMassProperties(const Aabb& box, const Inside& inside,
                                           const SamplingOptions& options) {
  const int replicas = std::max(options.replicas, 2);
  std::vector<VolumeMoments> moments(static_cast<size_t>(replicas));
  std::vector<std::int64_t> counts(static_cast<size_t>(replicas), 0);
  const Vec3 size = box.size();
  const double cell = size.prod() / static_cast<double>(options.points_per_replica);
  const Vec3 mid = 0.5 * (box.lower + box.upper);
  for (int r = 0; r < replicas; ++r) {
    UnitCubeSampler sampler(options.method, options.seed, r);
    VolumeMoments& m = moments[static_cast<size_t>(r)];
    std::int64_t n = 0;
    // Sums relative to the box centre keep x xᵀ − x̄ x̄ᵀ free of cancellation.
    Vec3 first = Vec3::Zero();
    Mat3 second = Mat3::Zero();
    for (std::int64_t i = 0; i < options.points_per_replica; ++i) {
      const Vec3 p = box.lower + sampler.Next().cwiseProduct(size);
      if (inside(p)) {
        ++n;
        const Vec3 d = p - mid;
        first += d;
        second.noalias() += d * d.transpose();
      }
    }
    counts[static_cast<size_t>(r)] = n;
    // Each inside point stands for a volume V_box/N (eq. 4) and carries mass m/n (eqs. 6–7).
    m.volume = cell * static_cast<double>(n);
    m.first = cell * (first + static_cast<double>(n) * mid);
    m.second = cell * (second + first * mid.transpose() + mid * first.transpose() +
                       static_cast<double>(n) * mid * mid.transpose());
  }
  SampledMassProperties out =
      CombineReplicas(moments, counts, options.points_per_replica, options.method);
  out.seed = options.seed;
  return out;
}

}  // namespace graindem
