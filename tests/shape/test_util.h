// Shared helpers of the shape tests: analytic shapes and the bundled NIST sand files.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/geometry/icosphere.h"
#include "engine/shape/real_spherical_harmonics.h"
#include "engine/shape/sh_surface.h"

namespace graindem::testing {

inline std::string NistFile(const std::string& number) {
  return std::string(GRAINDEM_SOURCE_DIR) + "/data/nist-sand-sh/MA106A-1-fine/MA106A-1-fine-anm-" +
         number + ".dat";
}

inline std::string NistFolder() {
  return std::string(GRAINDEM_SOURCE_DIR) + "/data/nist-sand-sh/MA106A-1-fine";
}

// Sphere of radius R as an SH surface: r = c_00 Y_00 with Y_00 = 1/√(4π).
inline ShSurface SphereSurface(double radius, int degree = 15) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(sh::CoefficientCount(degree));
  c[0] = radius * std::sqrt(4.0 * std::numbers::pi);
  return ShSurface::Create(degree, c).value();
}

// Radius of the ellipsoid x²/a² + y²/b² + z²/c² = 1 in direction u (unit).
inline double EllipsoidRadius(const Vec3& u, const Vec3& semi_axes) {
  return 1.0 / std::sqrt((u.array() / semi_axes.array()).square().sum());
}

// Points on an ellipsoid centred at `center`, along the directions of an icosphere.
inline std::vector<Vec3> EllipsoidPoints(const Vec3& semi_axes, const Vec3& center, int level) {
  std::vector<Vec3> points;
  for (const Vec3& u : MakeUnitIcosphere(level).vertices) {
    points.push_back(center + EllipsoidRadius(u, semi_axes) * u);
  }
  return points;
}

}  // namespace graindem::testing
