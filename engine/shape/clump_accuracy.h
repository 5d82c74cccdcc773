// How well a clump reproduces its particle: the paper's Table 1 metrics. Relative deviations
// of the clump's volume and of its three principal moments of inertia (PMI) from those of the
// SH particle, for the same density, each moment about the body's own centre of mass:
//   δV = (V_clump − V_particle)/V_particle,  δI_k = (I_k,clump − I_k,particle)/I_k,particle,
// with the moments in ascending order. The mean PMI deviation is the mean of |δI_k|.
#pragma once

#include "engine/geometry/mass_properties.h"
#include "engine/shape/sampled_mass_properties.h"

namespace graindem {

struct ClumpAccuracy {
  double volume_deviation = 0.0;           // signed, relative
  Vec3 moment_deviation = Vec3::Zero();    // signed, relative, ascending moments
  double mean_moment_deviation = 0.0;      // mean of |δI_k|
  double volume_deviation_error = 0.0;     // standard error from the clump sampling
  double mean_moment_deviation_error = 0.0;
};

ClumpAccuracy CompareClumpWithParticle(const SampledMassProperties& clump,
                                       const MassProperties& particle,
                                       const PrincipalFrame& particle_frame);

}  // namespace graindem
