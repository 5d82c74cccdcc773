#include "engine/analysis/mohr_coulomb.h"

#include <cmath>
#include <numbers>

namespace graindem {

StatusOr<MohrCoulombFit> FitMohrCoulomb(const std::vector<double>& sigma,
                                        const std::vector<double>& tau,
                                        MohrCoulombIntercept intercept) {
  if (sigma.size() != tau.size()) {
    return InvalidArgument("mohr_coulomb: normal_stress_pa and shear_stress_pa must have the same "
                           "length (got " + std::to_string(sigma.size()) + " and " +
                           std::to_string(tau.size()) + ")");
  }
  const size_t n = sigma.size();
  const bool origin = intercept == MohrCoulombIntercept::kThroughOrigin;
  if (n < (origin ? 1u : 2u)) {
    return InvalidArgument("mohr_coulomb: needs at least " + std::string(origin ? "1" : "2") +
                           " points (got " + std::to_string(n) + ")");
  }
  double ms = 0.0, mt = 0.0;
  if (!origin) {
    for (size_t k = 0; k < n; ++k) {
      ms += sigma[k];
      mt += tau[k];
    }
    ms /= static_cast<double>(n);
    mt /= static_cast<double>(n);
  }
  double sxx = 0.0, sxy = 0.0;
  for (size_t k = 0; k < n; ++k) {
    sxx += (sigma[k] - ms) * (sigma[k] - ms);
    sxy += (sigma[k] - ms) * (tau[k] - mt);
  }
  if (!(sxx > 0.0)) {
    return InvalidArgument(std::string("mohr_coulomb: normal_stress_pa needs ") +
                           (origin ? "a non-zero value" : "at least two distinct values"));
  }
  MohrCoulombFit fit;
  fit.points = static_cast<int>(n);
  fit.slope = sxy / sxx;
  fit.cohesion_pa = mt - fit.slope * ms;
  fit.friction_angle_deg = std::atan(fit.slope) * 180.0 / std::numbers::pi;
  // R² about the mean for the free line; through the origin the model has no constant, so the
  // uncentred total sum of squares is the consistent reference.
  double mean_tau = 0.0;
  for (double t : tau) mean_tau += t;
  mean_tau /= static_cast<double>(n);
  double ss_res = 0.0, ss_tot = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double r = tau[k] - (fit.cohesion_pa + fit.slope * sigma[k]);
    ss_res += r * r;
    const double d = origin ? tau[k] : tau[k] - mean_tau;
    ss_tot += d * d;
  }
  fit.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : (ss_res == 0.0 ? 1.0 : 0.0);
  return fit;
}

}  // namespace graindem
