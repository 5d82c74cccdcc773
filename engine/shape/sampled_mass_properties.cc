#include "engine/shape/sampled_mass_properties.h"

#include <cmath>

namespace graindem {

const char* SamplingMethodName(SamplingMethod method) {
  return method == SamplingMethod::kMonteCarlo ? "monte_carlo" : "quasi_monte_carlo";
}

UnitCubeSampler::UnitCubeSampler(SamplingMethod method, std::uint64_t seed, int replica)
    : method_(method), random_(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(replica) + 1) {
  if (method_ == SamplingMethod::kQuasiMonteCarlo) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // The first 2^k points form a (t, k, 3)-net; keep them all (the origin included, which
    // the shift moves to a random point) so the net property holds.
    shift_ = Vec3(u(random_), u(random_), u(random_));
  }
}

Vec3 UnitCubeSampler::Next() {
  if (method_ == SamplingMethod::kMonteCarlo) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double x = u(random_), y = u(random_), z = u(random_);
    return Vec3(x, y, z);
  }
  const auto s = sobol_.Next();
  Vec3 p(s[0] + shift_.x(), s[1] + shift_.y(), s[2] + shift_.z());
  for (int d = 0; d < 3; ++d) {
    if (p[d] >= 1.0) p[d] -= 1.0;
  }
  return p;
}

SampledMassProperties CombineReplicas(const std::vector<VolumeMoments>& replica_moments,
                                      const std::vector<std::int64_t>& replica_inside,
                                      std::int64_t points_per_replica, SamplingMethod method) {
  const int r = static_cast<int>(replica_moments.size());
  SampledMassProperties out;
  out.method = method;
  VolumeMoments pooled;
  for (const VolumeMoments& m : replica_moments) pooled += m;
  pooled.volume /= r;
  pooled.first /= r;
  pooled.second /= r;
  out.estimate = MassPropertiesFromMoments(pooled);
  out.principal = ComputePrincipalFrame(out.estimate.inertia);
  out.points = points_per_replica * r;
  out.replicas = r;
  for (std::int64_t n : replica_inside) out.inside += n;

  // Spread of the replica estimates; principal moments are compared in the pooled frame's
  // ascending order.
  double v_sum = 0, v_sq = 0;
  Vec3 c_sum = Vec3::Zero(), c_sq = Vec3::Zero(), pm_sum = Vec3::Zero(), pm_sq = Vec3::Zero();
  for (const VolumeMoments& m : replica_moments) {
    const MassProperties p = MassPropertiesFromMoments(m);
    const Vec3 pm = ComputePrincipalFrame(p.inertia).moments;
    v_sum += p.volume;
    v_sq += p.volume * p.volume;
    c_sum += p.centroid;
    c_sq += p.centroid.cwiseAbs2();
    pm_sum += pm;
    pm_sq += pm.cwiseAbs2();
  }
  auto standard_error = [r](double sum, double sq) {
    const double mean = sum / r;
    const double var = std::max(0.0, (sq - r * mean * mean) / (r - 1));
    return std::sqrt(var / r);
  };
  out.volume_error = standard_error(v_sum, v_sq);
  for (int d = 0; d < 3; ++d) {
    out.centroid_error = std::max(out.centroid_error, standard_error(c_sum[d], c_sq[d]));
    out.principal_moment_error[d] = standard_error(pm_sum[d], pm_sq[d]);
  }
  return out;
}

}  // namespace graindem
