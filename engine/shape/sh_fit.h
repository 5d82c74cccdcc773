// Least-squares fit of a spherical-harmonic surface to surface points (paper §2.2: boundary
// vertices V(x, y, z) → r(θ, φ) about the particle centre → coefficients of eq. 1).
//
// Solver: the design matrix A (points × (n+1)² basis values) is factorised by Householder QR
// with column pivoting (Eigen::ColPivHouseholderQR). The normal equations AᵀA c = Aᵀr would be
// faster but square the condition number; QR keeps it at κ(A), which matters when the points
// are clustered, and its pivoted R gives a rank decision and a condition estimate
// |R₀₀| / |R_kk| at no extra cost. For points spread evenly over all directions the columns
// are nearly orthogonal (orthonormal harmonics), κ(A) is close to 1 and the fit is exact for a
// band-limited surface.
//
// Failure modes reported as errors: fewer points than unknowns; non-finite points; points at
// the centre (no direction); directions so unevenly spread that κ(A) exceeds max_condition
// (e.g. a scan of one side only), reported with the share of directions covered; and points
// that are not star-shaped about the centre (a ray crosses the surface more than once), which
// no r(θ, φ) can represent.
#pragma once

#include <optional>
#include <vector>

#include "engine/core/status.h"
#include "engine/shape/real_spherical_harmonics.h"
#include "engine/shape/sh_surface.h"

namespace graindem {

struct ShFitOptions {
  int degree = sh::kDefaultDegree;
  // Expansion centre; the mean of the points when not given.
  std::optional<Vec3> center;
  // Largest accepted condition estimate of the design matrix.
  double max_condition = 1e6;
  // Refuse point sets that a ray from the centre crosses more than once (see
  // CountMultiplyCrossedDirections).
  bool require_star_shaped = true;
};

struct ShFitResult {
  ShSurface surface;     // about `center`
  Vec3 center = Vec3::Zero();
  double rms_residual = 0.0;  // [m]
  double max_residual = 0.0;  // [m]
  double condition_estimate = 0.0;
  double direction_coverage = 0.0;  // share of 80 equal direction cells holding a point
};

StatusOr<ShFitResult> FitShSurface(const std::vector<Vec3>& points, const ShFitOptions& options = {});

// Star-shape check of a point cloud about `center`: directions are binned on an icosphere
// whose cells hold about 16 points on average; within a cell the radii of a star-shaped
// surface vary continuously, while a ray crossing the surface twice shows as two separate
// clusters. Counts the cells whose sorted radii have a gap larger than `gap_fraction` of the
// cell's median radius.
int CountMultiplyCrossedDirections(const std::vector<Vec3>& points, const Vec3& center,
                                   double gap_fraction = 0.3);

}  // namespace graindem
