// A star-shaped particle surface r(θ, φ) = Σ c_nm Y_nm(θ, φ) (paper eq. 3) in the real basis
// of real_spherical_harmonics.h, about the expansion centre (the origin of its coordinates).
#pragma once

#include <Eigen/Core>

#include "engine/core/status.h"
#include "engine/geometry/vec.h"

namespace graindem {

struct ShRadiusAndGradient {
  double radius = 0.0;          // r [m]
  double d_theta = 0.0;         // ∂r/∂θ [m]
  double d_phi_over_sin = 0.0;  // (1/sin θ) ∂r/∂φ [m]
  Vec3 surface_gradient = Vec3::Zero();  // ∇_s r = r_θ e_θ + (r_φ / sin θ) e_φ [m]
};

class ShSurface {
 public:
  ShSurface() = default;
  // Coefficients in metres; there must be exactly (degree+1)² of them, all finite.
  static StatusOr<ShSurface> Create(int degree, Eigen::VectorXd coefficients);

  int degree() const { return degree_; }
  const Eigen::VectorXd& coefficients() const { return coefficients_; }

  double Radius(const Vec3& direction) const;
  ShRadiusAndGradient RadiusAndGradient(const Vec3& direction) const;
  // r(u)·u for the unit vector u of `direction`.
  Vec3 SurfacePoint(const Vec3& direction) const;
  // Outward unit normal at the surface point in `direction`: the gradient of
  // F(x) = |x| − r(x/|x|) is u − ∇_s r / r there.
  Vec3 OutwardNormal(const Vec3& direction) const;
  // Whether a point lies inside (|x| ≤ r(x/|x|)); the expansion centre is inside.
  bool Contains(const Vec3& point) const;
  // Radius of the sphere about the centre that encloses the surface, from a bound that is
  // safe for any direction: max over a fine icosphere plus the mesh chordal error margin.
  double BoundingRadius() const;
  // Same surface with all lengths multiplied by `factor`.
  ShSurface Scaled(double factor) const;

 private:
  int degree_ = 0;
  Eigen::VectorXd coefficients_;
};

}  // namespace graindem
