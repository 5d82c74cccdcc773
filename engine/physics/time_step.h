// Time-step rules. The Rayleigh time of a sphere, t_R = π r √(ρ/G) / (0.1631ν + 0.8766) with
// G = Y/(2(1+ν)) (Li, Xu & Thornton 2005; the LIGGGHTS/EDEM convention), bounds the step of an
// explicit DEM integration; the step is chosen as a fraction of the smallest t_R in the scene.
#pragma once

#include <cmath>
#include <numbers>

namespace graindem {

// Default fraction of the Rayleigh time used when no step is given.
inline constexpr double kDefaultRayleighFraction = 0.1;
// Largest fraction accepted without an explicit override ("force"). Above ~0.3 t_R contacts
// at impact speeds of order 10 m/s are resolved by too few steps (docs/engine.md).
inline constexpr double kMaxRayleighFraction = 0.3;

inline double RayleighTime(double radius, double density, double youngs_modulus,
                           double poisson_ratio) {
  const double shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson_ratio + 0.8766);
}

// Duration of an elastic Hertz impact at relative normal speed v (Johnson 1985):
// t_c = 2.868 (m*² / (R* E*² v))^(1/5).
inline double HertzContactTime(double m_eff, double r_eff, double y_eff, double speed) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * y_eff * y_eff * speed), 0.2);
}

}  // namespace graindem
