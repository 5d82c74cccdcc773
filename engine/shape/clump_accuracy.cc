#include "engine/shape/clump_accuracy.h"

#include <cmath>

namespace graindem {

ClumpAccuracy CompareClumpWithParticle(const SampledMassProperties& clump,
                                       const MassProperties& particle,
                                       const PrincipalFrame& particle_frame) {
  ClumpAccuracy a;
  a.volume_deviation = (clump.estimate.volume - particle.volume) / particle.volume;
  a.volume_deviation_error = clump.volume_error / particle.volume;
  double error_sq = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double ref = particle_frame.moments[k];
    a.moment_deviation[k] = (clump.principal.moments[k] - ref) / ref;
    a.mean_moment_deviation += std::abs(a.moment_deviation[k]) / 3.0;
    const double e = clump.principal_moment_error[k] / ref / 3.0;
    error_sq += e * e;
  }
  a.mean_moment_deviation_error = std::sqrt(error_sq);
  return a;
}

}  // namespace graindem
