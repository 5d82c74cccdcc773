#include "engine/shape/sh_fit.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "engine/geometry/icosphere.h"

namespace graindem {
namespace {

std::string ThreeDigits(double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", value);
  return buf;
}

// Index of the icosphere vertex nearest to a direction (brute force; the bins are few).
int NearestDirection(const std::vector<Vec3>& dirs, const Vec3& u) {
  int best = 0;
  double best_dot = -2.0;
  for (int i = 0; i < static_cast<int>(dirs.size()); ++i) {
    const double d = dirs[i].dot(u);
    if (d > best_dot) best_dot = d, best = i;
  }
  return best;
}

double DirectionCoverage(const std::vector<Vec3>& directions) {
  // 80 cells: the faces of the level-1 icosphere, represented by their centroids.
  const TriangleMesh ico = MakeUnitIcosphere(1);
  std::vector<Vec3> cells;
  for (const auto& t : ico.triangles) {
    cells.push_back((ico.vertices[t[0]] + ico.vertices[t[1]] + ico.vertices[t[2]]).normalized());
  }
  std::vector<bool> hit(cells.size(), false);
  for (const Vec3& u : directions) hit[static_cast<size_t>(NearestDirection(cells, u))] = true;
  return static_cast<double>(std::count(hit.begin(), hit.end(), true)) /
         static_cast<double>(cells.size());
}

}  // namespace

int CountMultiplyCrossedDirections(const std::vector<Vec3>& points, const Vec3& center,
                                   double gap_fraction) {
  // Finest icosphere level with at least ~16 points per vertex cell.
  int level = 0;
  while (level < 5 && 16.0 * (10.0 * std::pow(4.0, level + 1) + 2.0) <= static_cast<double>(points.size())) {
    ++level;
  }
  const TriangleMesh ico = MakeUnitIcosphere(level);
  std::vector<std::vector<double>> radii(ico.vertices.size());
  for (const Vec3& p : points) {
    const Vec3 d = p - center;
    const double r = d.norm();
    if (r > 0) radii[static_cast<size_t>(NearestDirection(ico.vertices, d / r))].push_back(r);
  }
  int crossed = 0;
  for (auto& cell : radii) {
    if (cell.size() < 2) continue;
    std::sort(cell.begin(), cell.end());
    const double median = cell[cell.size() / 2];
    for (size_t i = 1; i < cell.size(); ++i) {
      if (cell[i] - cell[i - 1] > gap_fraction * median) {
        ++crossed;
        break;
      }
    }
  }
  return crossed;
}

StatusOr<ShFitResult> FitShSurface(const std::vector<Vec3>& points, const ShFitOptions& options) {
  if (options.degree < 0) return InvalidArgument("SH fit: degree must be ≥ 0");
  const int unknowns = sh::CoefficientCount(options.degree);
  const int n = static_cast<int>(points.size());
  if (n == 0) return InvalidArgument("SH fit: no surface points");
  for (int i = 0; i < n; ++i) {
    if (!points[i].allFinite()) {
      return InvalidArgument("SH fit: surface point " + std::to_string(i) + " is not finite (NaN or Inf)");
    }
  }
  if (n < unknowns) {
    return InvalidArgument("SH fit: " + std::to_string(n) + " points cannot determine the " +
                           std::to_string(unknowns) + " coefficients of degree " +
                           std::to_string(options.degree) + " (fewer points than unknowns; use "
                           "several times more points, or a lower degree)");
  }
  Vec3 center = Vec3::Zero();
  if (options.center) {
    center = *options.center;
    if (!center.allFinite()) return InvalidArgument("SH fit: the centre is not finite");
  } else {
    for (const Vec3& p : points) center += p;
    center /= static_cast<double>(n);
  }

  std::vector<Vec3> directions(static_cast<size_t>(n));
  Eigen::VectorXd radius(n);
  double mean_radius = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec3 d = points[i] - center;
    radius[i] = d.norm();
    mean_radius += radius[i];
  }
  mean_radius /= n;
  for (int i = 0; i < n; ++i) {
    if (radius[i] <= 1e-12 * mean_radius) {
      return InvalidArgument("SH fit: surface point " + std::to_string(i) +
                             " coincides with the expansion centre, so it has no direction");
    }
    directions[static_cast<size_t>(i)] = (points[i] - center) / radius[i];
  }
  if (options.require_star_shaped) {
    const int crossed = CountMultiplyCrossedDirections(points, center);
    if (crossed > 0) {
      return FailedPrecondition(
          "SH fit: the points are not star-shaped about the centre: in " + std::to_string(crossed) +
          " direction cells a ray from the centre meets the surface more than once, which a "
          "radius function r(θ, φ) cannot represent");
    }
  }

  Eigen::MatrixXd a(n, unknowns);
  Eigen::VectorXd row(unknowns);
  for (int i = 0; i < n; ++i) {
    sh::EvaluateBasis(options.degree, directions[static_cast<size_t>(i)], row);
    a.row(i) = row.transpose();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::VectorXd diag = qr.matrixR().diagonal().cwiseAbs();
  const double condition = diag.minCoeff() > 0 ? diag.maxCoeff() / diag.minCoeff()
                                               : std::numeric_limits<double>::infinity();
  const double coverage = DirectionCoverage(directions);
  if (!(condition <= options.max_condition)) {
    return FailedPrecondition(
        "SH fit: the points are too unevenly spread over directions to determine degree " +
        std::to_string(options.degree) + " (condition estimate " + ThreeDigits(condition) +
        " > " + ThreeDigits(options.max_condition) + "; they cover " +
        std::to_string(static_cast<int>(std::lround(100.0 * coverage))) +
        "% of directions). Sample the whole surface or lower the degree");
  }
  Eigen::VectorXd c = qr.solve(radius);
  auto surface = ShSurface::Create(options.degree, std::move(c));
  if (!surface.ok()) return surface.status();
  const Eigen::VectorXd residual = a * surface->coefficients() - radius;
  ShFitResult out;
  out.surface = std::move(surface.value());
  out.center = center;
  out.rms_residual = std::sqrt(residual.squaredNorm() / n);
  out.max_residual = residual.cwiseAbs().maxCoeff();
  out.condition_estimate = condition;
  out.direction_coverage = coverage;
  return out;
}

}  // namespace graindem
