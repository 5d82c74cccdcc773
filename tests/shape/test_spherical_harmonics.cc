// Real SH basis against theory: orthonormality (exact quadrature), closed forms of low
// degrees, the surface gradient against finite differences, and the pole limit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/shape/gauss_legendre.h"
#include "engine/shape/real_spherical_harmonics.h"
#include "engine/shape/sh_surface.h"

namespace graindem {
namespace {

TEST(GaussLegendre, IntegratesPolynomialsUpToDegree2nMinus1) {
  const GaussLegendreRule rule = MakeGaussLegendreRule(12);
  for (int k = 0; k <= 23; ++k) {
    double sum = 0;
    for (size_t i = 0; i < rule.nodes.size(); ++i) sum += rule.weights[i] * std::pow(rule.nodes[i], k);
    const double exact = (k % 2 == 1) ? 0.0 : 2.0 / (k + 1);
    EXPECT_NEAR(sum, exact, 1e-14) << "x^" << k;
  }
}

TEST(RealSphericalHarmonics, AreOrthonormalOnTheSphere) {
  const int degree = 15;
  const int k = sh::CoefficientCount(degree);
  // Products of two degree-15 functions have degree 30: 16 Gauss nodes, 31 azimuths suffice.
  const GaussLegendreRule rule = MakeGaussLegendreRule(16);
  const int n_phi = 32;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd y(k);
  for (size_t i = 0; i < rule.nodes.size(); ++i) {
    for (int j = 0; j < n_phi; ++j) {
      const double phi = 2 * std::numbers::pi * (j + 0.3) / n_phi;
      sh::EvaluateBasis(degree, sh::DirectionFromAngles(std::acos(rule.nodes[i]), phi), y);
      gram += rule.weights[i] * (2 * std::numbers::pi / n_phi) * y * y.transpose();
    }
  }
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RealSphericalHarmonics, MatchClosedFormsOfLowDegree) {
  const double pi = std::numbers::pi;
  Eigen::VectorXd y(sh::CoefficientCount(2));
  const Vec3 u = Vec3(0.3, -0.5, 0.8).normalized();
  sh::EvaluateBasis(2, u, y);
  // Real harmonics without the Condon–Shortley phase, in Cartesian form.
  EXPECT_NEAR(y[sh::CoefficientIndex(0, 0)], 0.5 / std::sqrt(pi), 1e-15);
  EXPECT_NEAR(y[sh::CoefficientIndex(1, 0)], std::sqrt(3 / (4 * pi)) * u.z(), 1e-15);
  EXPECT_NEAR(y[sh::CoefficientIndex(1, 1)], std::sqrt(3 / (4 * pi)) * u.x(), 1e-15);
  EXPECT_NEAR(y[sh::CoefficientIndex(1, -1)], std::sqrt(3 / (4 * pi)) * u.y(), 1e-15);
  EXPECT_NEAR(y[sh::CoefficientIndex(2, 0)], std::sqrt(5 / (16 * pi)) * (3 * u.z() * u.z() - 1), 1e-15);
  EXPECT_NEAR(y[sh::CoefficientIndex(2, 1)], std::sqrt(15 / (4 * pi)) * u.x() * u.z(), 1e-15);
  EXPECT_NEAR(y[sh::CoefficientIndex(2, -2)], std::sqrt(15 / (4 * pi)) * u.x() * u.y(), 1e-15);
  EXPECT_NEAR(y[sh::CoefficientIndex(2, 2)], std::sqrt(15 / (16 * pi)) * (u.x() * u.x() - u.y() * u.y()), 1e-15);
}

ShSurface RandomSurface(int degree, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd c(sh::CoefficientCount(degree));
  for (int n = 0; n <= degree; ++n) {
    for (int m = -n; m <= n; ++m) c[sh::CoefficientIndex(n, m)] = g(random) * 0.05 / (1 + n * n);
  }
  c[0] = 3.5;
  return ShSurface::Create(degree, c).value();
}

TEST(ShSurface, GradientMatchesFiniteDifferences) {
  const ShSurface s = RandomSurface(15, 3);
  const double h = 1e-6;
  for (double theta : {0.4, 1.3, 2.9}) {
    for (double phi : {0.1, 2.0, 4.5}) {
      const ShRadiusAndGradient g = s.RadiusAndGradient(sh::DirectionFromAngles(theta, phi));
      const double dt = (s.Radius(sh::DirectionFromAngles(theta + h, phi)) -
                         s.Radius(sh::DirectionFromAngles(theta - h, phi))) / (2 * h);
      const double dp = (s.Radius(sh::DirectionFromAngles(theta, phi + h)) -
                         s.Radius(sh::DirectionFromAngles(theta, phi - h))) / (2 * h);
      EXPECT_NEAR(g.d_theta, dt, 1e-7);
      EXPECT_NEAR(g.d_phi_over_sin, dp / std::sin(theta), 1e-7);
    }
  }
}

TEST(ShSurface, GradientIsFiniteAndContinuousAtThePoles) {
  const ShSurface s = RandomSurface(15, 4);
  const ShRadiusAndGradient at_pole = s.RadiusAndGradient(Vec3::UnitZ());
  const ShRadiusAndGradient near_pole = s.RadiusAndGradient(sh::DirectionFromAngles(1e-7, 0.0));
  ASSERT_TRUE(at_pole.surface_gradient.allFinite());
  EXPECT_NEAR((at_pole.surface_gradient - near_pole.surface_gradient).norm(), 0.0, 1e-5);
}

TEST(ShSurface, NormalOfASphereIsRadial) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(sh::CoefficientCount(4));
  c[0] = 2.0;
  const ShSurface s = ShSurface::Create(4, c).value();
  const Vec3 u = Vec3(1, 2, -2).normalized();
  EXPECT_NEAR((s.OutwardNormal(u) - u).norm(), 0.0, 1e-14);
  EXPECT_TRUE(s.Contains(0.99 * s.SurfacePoint(u)));
  EXPECT_FALSE(s.Contains(1.01 * s.SurfacePoint(u)));
}

TEST(ShSurface, CreateRejectsWrongCountAndNaN) {
  EXPECT_FALSE(ShSurface::Create(2, Eigen::VectorXd::Ones(8)).ok());
  Eigen::VectorXd c = Eigen::VectorXd::Ones(9);
  c[4] = std::nan("");
  const auto bad = ShSurface::Create(2, c);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace graindem
