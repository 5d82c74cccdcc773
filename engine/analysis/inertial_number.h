// Inertial number of a sheared granular layer, I = γ̇ d / √(p/ρ) (GDR MiDi 2004): the ratio of
// the time a grain needs to rearrange under the confining pressure to the shear time. I < 1e-3
// is the quasi-static regime in which a test's strength no longer depends on the shear rate.
// In the shear box γ̇ is taken as v / H (shear velocity over specimen height): the strain rate
// averaged over the specimen. Strain localises in a band of ~10 d, so the band's own I is larger
// by H / (10 d); both are reported in docs/direct-shear.md.
#pragma once

#include <cmath>

namespace graindem {

inline double InertialNumber(double shear_rate, double diameter, double pressure,
                             double density) {
  if (!(pressure > 0.0)) return 0.0;
  return shear_rate * diameter / std::sqrt(pressure / density);
}

}  // namespace graindem
