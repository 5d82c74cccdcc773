#include "engine/shape/sh_surface.h"

#include <cmath>
#include <string>

#include "engine/geometry/icosphere.h"
#include "engine/shape/real_spherical_harmonics.h"

namespace graindem {

StatusOr<ShSurface> ShSurface::Create(int degree, Eigen::VectorXd coefficients) {
  if (degree < 0) return InvalidArgument("spherical-harmonic degree must be ≥ 0, got " + std::to_string(degree));
  if (coefficients.size() != sh::CoefficientCount(degree)) {
    return InvalidArgument("degree " + std::to_string(degree) + " needs " +
                           std::to_string(sh::CoefficientCount(degree)) + " coefficients, got " +
                           std::to_string(coefficients.size()));
  }
  for (Eigen::Index i = 0; i < coefficients.size(); ++i) {
    if (!std::isfinite(coefficients[i])) {
      return InvalidArgument("spherical-harmonic coefficient " + std::to_string(i) +
                             " is not finite");
    }
  }
  ShSurface s;
  s.degree_ = degree;
  s.coefficients_ = std::move(coefficients);
  return s;
}

double ShSurface::Radius(const Vec3& direction) const {
  thread_local Eigen::VectorXd basis;
  basis.resize(coefficients_.size());
  sh::EvaluateBasis(degree_, direction, basis);
  return basis.dot(coefficients_);
}

ShRadiusAndGradient ShSurface::RadiusAndGradient(const Vec3& direction) const {
  thread_local Eigen::VectorXd v, dt, dp;
  v.resize(coefficients_.size());
  dt.resize(coefficients_.size());
  dp.resize(coefficients_.size());
  sh::EvaluateBasisWithGradient(degree_, direction, v, dt, dp);
  ShRadiusAndGradient out;
  out.radius = v.dot(coefficients_);
  out.d_theta = dt.dot(coefficients_);
  out.d_phi_over_sin = dp.dot(coefficients_);
  Vec3 e_theta, e_phi;
  sh::TangentFrame(direction, &e_theta, &e_phi);
  out.surface_gradient = out.d_theta * e_theta + out.d_phi_over_sin * e_phi;
  return out;
}

Vec3 ShSurface::SurfacePoint(const Vec3& direction) const {
  const Vec3 u = direction.normalized();
  return Radius(u) * u;
}

Vec3 ShSurface::OutwardNormal(const Vec3& direction) const {
  const Vec3 u = direction.normalized();
  const ShRadiusAndGradient g = RadiusAndGradient(u);
  return (u - g.surface_gradient / g.radius).normalized();
}

bool ShSurface::Contains(const Vec3& point) const {
  const double d = point.norm();
  if (d == 0.0) return true;
  return d <= Radius(point);
}

double ShSurface::BoundingRadius() const {
  // Level 5 spaces directions about 2.3° apart; between samples r can exceed the sampled
  // maximum by at most |∇_s r|·Δθ, so add that margin with the largest gradient seen.
  const TriangleMesh dirs = MakeUnitIcosphere(5);
  double r_max = 0.0, slope_max = 0.0;
  for (const Vec3& u : dirs.vertices) {
    const ShRadiusAndGradient g = RadiusAndGradient(u);
    r_max = std::max(r_max, g.radius);
    slope_max = std::max(slope_max, g.surface_gradient.norm());
  }
  const double spacing = 0.04;  // rad, a bound on the distance from any direction to a sample
  return r_max + 2.0 * slope_max * spacing;
}

ShSurface ShSurface::Scaled(double factor) const {
  ShSurface s = *this;
  s.coefficients_ *= factor;
  return s;
}

}  // namespace graindem
