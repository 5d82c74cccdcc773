// Real, orthonormal spherical harmonics up to degree n_max, the basis in which the engine
// stores particle surfaces r(θ, φ) (paper eqs. 1–3, written in real form).
//
// Convention (no Condon–Shortley phase; ∫ Y_a Y_b dΩ = δ_ab over the unit sphere):
//   Y_n0  = K_n0 P_n^0(cos θ)
//   Y_nm  = √2 K_nm P_n^m(cos θ) cos(mφ)     (m > 0)
//   Y_n,−m = √2 K_nm P_n^m(cos θ) sin(mφ)    (m > 0)
//   K_nm = √((2n+1)/(4π) · (n−m)!/(n+m)!),  P_n^m(x) = (1−x²)^{m/2} dᵐP_n(x)/dxᵐ (no (−1)^m).
// Coefficient (n, m) is stored at index n² + n + m, so degree n_max has (n_max+1)² of them.
// θ is the polar angle from +z, φ the azimuth from +x towards +y.
#pragma once

#include <Eigen/Core>

#include "engine/geometry/vec.h"

namespace graindem::sh {

inline constexpr int kDefaultDegree = 15;

constexpr int CoefficientCount(int degree) { return (degree + 1) * (degree + 1); }
constexpr int CoefficientIndex(int n, int m) { return n * n + n + m; }

// Y values at the direction of `direction` (need not be unit length, must be non-zero).
void EvaluateBasis(int degree, const Vec3& direction, Eigen::Ref<Eigen::VectorXd> values);

// Values and the two components of the surface gradient, in the local (e_θ, e_φ) frame:
// d_theta = ∂Y/∂θ and d_phi_over_sin = (1/sin θ) ∂Y/∂φ. The second is finite at the poles,
// computed from P_n^m / sin θ by the same recurrence, so it needs no special case there.
void EvaluateBasisWithGradient(int degree, const Vec3& direction,
                               Eigen::Ref<Eigen::VectorXd> values,
                               Eigen::Ref<Eigen::VectorXd> d_theta,
                               Eigen::Ref<Eigen::VectorXd> d_phi_over_sin);

// Unit vector of spherical angles (θ, φ).
Vec3 DirectionFromAngles(double theta, double phi);

// Local tangent frame at a direction: e_θ (towards increasing θ) and e_φ. At the poles, where
// φ is undefined, φ = 0 is used, matching EvaluateBasis.
void TangentFrame(const Vec3& direction, Vec3* e_theta, Vec3* e_phi);

}  // namespace graindem::sh
