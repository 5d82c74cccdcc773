// Mohr–Coulomb failure line through (σn, τ) points (paper §5.1, Fig. 10): τ = c + σn tan φ,
// fitted by ordinary least squares. The bulk friction angle is φ = atan(slope), c the cohesion
// intercept; R² = 1 − SS_res/SS_tot. The paper reads φ from "the slope of the fitting curve";
// whether the line is free or forced through the origin (c = 0, for a cohesionless sand) is a
// named option, since the two give different φ when the points are not exactly on a line.
#pragma once

#include <vector>

#include "engine/core/status.h"

namespace graindem {

enum class MohrCoulombIntercept { kFree, kThroughOrigin };

struct MohrCoulombFit {
  double friction_angle_deg = 0.0;
  double cohesion_pa = 0.0;
  double slope = 0.0;  // tan φ
  double r_squared = 0.0;
  int points = 0;
};

// Needs ≥ 2 points with at least two distinct σn (≥ 1 with σn ≠ 0 through the origin).
StatusOr<MohrCoulombFit> FitMohrCoulomb(const std::vector<double>& normal_stress_pa,
                                        const std::vector<double>& shear_stress_pa,
                                        MohrCoulombIntercept intercept = MohrCoulombIntercept::kFree);

}  // namespace graindem
