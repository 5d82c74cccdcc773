#include "engine/shape/real_spherical_harmonics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace graindem::sh {
namespace {

// Fully normalised associated Legendre functions Q_n^m = K_nm P_n^m(x) by the standard stable
// three-term recurrences (no factorials, accurate far beyond degree 15):
//   Q_0^0 = 1/√(4π),  Q_m^m = √((2m+1)/(2m)) s Q_{m−1}^{m−1},  Q_{m+1}^m = √(2m+3) x Q_m^m,
//   Q_n^m = a_nm (x Q_{n−1}^m − b_nm Q_{n−2}^m),
//   a_nm = √((4n²−1)/(n²−m²)),  b_nm = √(((n−1)²−m²)/(4(n−1)²−1)).
// With `over_s`, the same recurrence run from Q_m^m/s yields Q_n^m / s for m ≥ 1.
void NormalisedLegendre(int degree, double x, double s, bool over_s, std::vector<double>& q) {
  const int stride = degree + 1;
  q.assign(static_cast<size_t>(stride * stride), 0.0);
  auto at = [&](int n, int m) -> double& { return q[static_cast<size_t>(n * stride + m)]; };
  double diagonal = 1.0 / std::sqrt(4.0 * std::numbers::pi);  // Q_m^m for the current m
  for (int m = 0; m <= degree; ++m) {
    if (m > 0) {
      const double factor = std::sqrt((2.0 * m + 1.0) / (2.0 * m));
      // Q_m^m/s = factor · Q_{m−1}^{m−1}; Q_m^m = that times s.
      const double mm_over_s = factor * diagonal;
      diagonal = mm_over_s * s;
      at(m, m) = over_s ? mm_over_s : diagonal;
    } else {
      at(0, 0) = over_s ? 0.0 : diagonal;
      if (over_s) continue;  // Q_n^0 / s is not needed (and not finite at the poles)
    }
    if (m + 1 <= degree) at(m + 1, m) = std::sqrt(2.0 * m + 3.0) * x * at(m, m);
    for (int n = m + 2; n <= degree; ++n) {
      const double nn = n, mm = m;
      const double a = std::sqrt((4.0 * nn * nn - 1.0) / (nn * nn - mm * mm));
      const double b = std::sqrt(((nn - 1.0) * (nn - 1.0) - mm * mm) /
                                 (4.0 * (nn - 1.0) * (nn - 1.0) - 1.0));
      at(n, m) = a * (x * at(n - 1, m) - b * at(n - 2, m));
    }
  }
}

struct Angles {
  double x, s;                      // cos θ, sin θ
  std::vector<double> cos_m, sin_m;  // cos(mφ), sin(mφ)
};

Angles MakeAngles(int degree, const Vec3& direction) {
  const Vec3 u = direction.normalized();
  Angles a;
  a.x = std::clamp(u.z(), -1.0, 1.0);
  const double rho = std::hypot(u.x(), u.y());
  a.s = rho;
  const double c1 = rho > 0 ? u.x() / rho : 1.0, s1 = rho > 0 ? u.y() / rho : 0.0;
  a.cos_m.resize(static_cast<size_t>(degree + 1));
  a.sin_m.resize(static_cast<size_t>(degree + 1));
  a.cos_m[0] = 1.0;
  a.sin_m[0] = 0.0;
  // Angle addition: (cos, sin)(mφ) from ((m−1)φ) and φ, avoiding one trig call per order.
  for (int m = 1; m <= degree; ++m) {
    a.cos_m[m] = a.cos_m[m - 1] * c1 - a.sin_m[m - 1] * s1;
    a.sin_m[m] = a.sin_m[m - 1] * c1 + a.cos_m[m - 1] * s1;
  }
  return a;
}

}  // namespace

Vec3 DirectionFromAngles(double theta, double phi) {
  return Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

void TangentFrame(const Vec3& direction, Vec3* e_theta, Vec3* e_phi) {
  const Vec3 u = direction.normalized();
  const double rho = std::hypot(u.x(), u.y());
  const double c = rho > 0 ? u.x() / rho : 1.0, s = rho > 0 ? u.y() / rho : 0.0;
  *e_theta = Vec3(u.z() * c, u.z() * s, -rho);
  *e_phi = Vec3(-s, c, 0.0);
}

void EvaluateBasis(int degree, const Vec3& direction, Eigen::Ref<Eigen::VectorXd> values) {
  const Angles a = MakeAngles(degree, direction);
  thread_local std::vector<double> q;
  NormalisedLegendre(degree, a.x, a.s, false, q);
  const int stride = degree + 1;
  for (int n = 0; n <= degree; ++n) {
    values[CoefficientIndex(n, 0)] = q[static_cast<size_t>(n * stride)];
    for (int m = 1; m <= n; ++m) {
      const double p = std::numbers::sqrt2 * q[static_cast<size_t>(n * stride + m)];
      values[CoefficientIndex(n, m)] = p * a.cos_m[m];
      values[CoefficientIndex(n, -m)] = p * a.sin_m[m];
    }
  }
}

void EvaluateBasisWithGradient(int degree, const Vec3& direction,
                               Eigen::Ref<Eigen::VectorXd> values,
                               Eigen::Ref<Eigen::VectorXd> d_theta,
                               Eigen::Ref<Eigen::VectorXd> d_phi_over_sin) {
  const Angles a = MakeAngles(degree, direction);
  thread_local std::vector<double> q, q_over_s;
  NormalisedLegendre(degree, a.x, a.s, false, q);
  NormalisedLegendre(degree, a.x, a.s, true, q_over_s);
  const int stride = degree + 1;
  auto Q = [&](int n, int m) {
    return (m < 0 || m > n) ? 0.0 : q[static_cast<size_t>(n * stride + m)];
  };
  for (int n = 0; n <= degree; ++n) {
    const double nn = n;
    // dQ_n^m/dθ = ½[√((n+m)(n−m+1)) Q_n^{m−1} − √((n−m)(n+m+1)) Q_n^{m+1}] for m ≥ 1, and
    // dQ_n^0/dθ = −√(n(n+1)) Q_n^1 (ladder relations of P_n^m without the phase factor).
    values[CoefficientIndex(n, 0)] = Q(n, 0);
    d_theta[CoefficientIndex(n, 0)] = -std::sqrt(nn * (nn + 1.0)) * Q(n, 1);
    d_phi_over_sin[CoefficientIndex(n, 0)] = 0.0;
    for (int m = 1; m <= n; ++m) {
      const double mm = m;
      const double dq = 0.5 * (std::sqrt((nn + mm) * (nn - mm + 1.0)) * Q(n, m - 1) -
                               std::sqrt((nn - mm) * (nn + mm + 1.0)) * Q(n, m + 1));
      const double p = std::numbers::sqrt2 * Q(n, m);
      const double dp = std::numbers::sqrt2 * dq;
      const double p_over_s = std::numbers::sqrt2 * q_over_s[static_cast<size_t>(n * stride + m)];
      values[CoefficientIndex(n, m)] = p * a.cos_m[m];
      values[CoefficientIndex(n, -m)] = p * a.sin_m[m];
      d_theta[CoefficientIndex(n, m)] = dp * a.cos_m[m];
      d_theta[CoefficientIndex(n, -m)] = dp * a.sin_m[m];
      d_phi_over_sin[CoefficientIndex(n, m)] = -mm * p_over_s * a.sin_m[m];
      d_phi_over_sin[CoefficientIndex(n, -m)] = mm * p_over_s * a.cos_m[m];
    }
  }
}

}  // namespace graindem::sh
