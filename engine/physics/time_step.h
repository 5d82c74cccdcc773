// Time-step rules. The Rayleigh time of a sphere, t_R = π r √(ρ/G) / (0.1631ν + 0.8766) with
// G = Y/(2(1+ν)) (Li, Xu & Thornton 2005; the LIGGGHTS/EDEM convention), bounds the step of an
// explicit DEM integration; the step is chosen as a fraction of the smallest t_R in the scene.
//
// ChooseTimeStep is the one place every World's step is chosen (scenes, specimens, direct
// shear); the choice it returns says which sphere limits it and is recorded in the result files.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/physics/bodies.h"
#include "engine/physics/material.h"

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

// One member sphere as the Rayleigh rule sees it.
struct RayleighSphere {
  double radius = 0.0;          // [m]
  double density = 0.0;         // of its body [kg/m³]
  double youngs_modulus = 0.0;  // [Pa]
  double poisson_ratio = 0.0;
  Index body = -1;
  Index member = -1;
};

// What a stage asks for: a given step, or a fraction of the smallest Rayleigh time.
struct TimeStepRequest {
  double time_step = 0.0;          // [s]; > 0: this step
  double rayleigh_fraction = 0.0;  // used when time_step is 0; 0 → kDefaultRayleighFraction
  double fallback_step = 0.0;      // [s]; the step of a world without spheres
};

// The step a World runs with, and why.
struct TimeStepChoice {
  double time_step = 0.0;      // [s]
  double rayleigh_time = 0.0;  // smallest in the world [s]; +∞ without spheres
  double fraction = 0.0;       // time_step / rayleigh_time (0 without spheres)
  bool given = false;          // the step was given, not derived
  // The sphere of the smallest Rayleigh time (−1 without spheres) and its radius [m].
  Index limiting_body = -1;
  Index limiting_member = -1;
  double limiting_radius = 0.0;

  // One line for run files, result files and job status, e.g. "1.60e-07 s = 0.1 t_R; t_R =
  // 1.60e-06 s of member 12 (body 12, r = 0.50 mm): Rayleigh rule".
  std::string Describe() const;
};

// The step for these spheres (the smallest Rayleigh time over all of them, first in order on
// ties). The caller checks a given step against its own limit.
TimeStepChoice ChooseTimeStep(const std::vector<RayleighSphere>& spheres,
                              const TimeStepRequest& request);

// Every member sphere of these bodies, with each body's density mass/volume, or `density` when
// it is > 0 (lab stages: the specimen's grain density), and the elastic constants of the
// member's material.
std::vector<RayleighSphere> RayleighSpheresOf(const Bodies& bodies, const MemberSpheres& members,
                                              const MaterialTable& materials, double density = 0.0);

}  // namespace graindem
