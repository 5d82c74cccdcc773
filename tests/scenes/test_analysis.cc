// The analysis measures against values derived by hand: Mohr–Coulomb on exact lines, fabric
// anisotropy of isotropic and parallel sets, rose histogram, strong contacts, I_m, coordination.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/analysis/coordination_number.h"
#include "engine/analysis/fabric_tensor.h"
#include "engine/analysis/friction_mobilisation.h"
#include "engine/analysis/mohr_coulomb.h"
#include "engine/analysis/rose_histogram.h"
#include "engine/analysis/strong_contacts.h"
#include "engine/analysis/void_ratio.h"
#include "engine/analysis/inertial_number.h"

namespace graindem {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(MohrCoulomb, RecoversAKnownLineExactly) {
  const double phi = 37.0, c = 4.5e3;
  std::vector<double> sigma = {25e3, 50e3, 75e3, 100e3}, tau;
  for (double s : sigma) tau.push_back(c + s * std::tan(phi * kDeg));
  auto fit = FitMohrCoulomb(sigma, tau);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->friction_angle_deg, phi, 1e-10);
  EXPECT_NEAR(fit->cohesion_pa, c, 1e-6);
  EXPECT_NEAR(fit->r_squared, 1.0, 1e-14);
  EXPECT_EQ(fit->points, 4);
}

TEST(MohrCoulomb, ThroughOriginRecoversACohesionlessLine) {
  std::vector<double> sigma = {25e3, 50e3, 100e3}, tau;
  for (double s : sigma) tau.push_back(s * std::tan(40.0 * kDeg));
  auto fit = FitMohrCoulomb(sigma, tau, MohrCoulombIntercept::kThroughOrigin);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->friction_angle_deg, 40.0, 1e-10);
  EXPECT_EQ(fit->cohesion_pa, 0.0);
  EXPECT_NEAR(fit->r_squared, 1.0, 1e-14);
}

TEST(MohrCoulomb, ScatterLowersRSquaredAndBadInputIsRefused) {
  auto fit = FitMohrCoulomb({1.0, 2.0, 3.0, 4.0}, {1.0, 3.0, 2.0, 4.0});
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->slope, 0.8, 1e-12);      // by hand: Sxy/Sxx = 4/5
  EXPECT_NEAR(fit->r_squared, 0.64, 1e-12);  // 1 − 1.8/5
  EXPECT_FALSE(FitMohrCoulomb({1.0}, {1.0}).ok());
  auto same = FitMohrCoulomb({5.0, 5.0}, {1.0, 2.0});
  ASSERT_FALSE(same.ok());
  EXPECT_NE(same.status().message().find("normal_stress_pa"), std::string::npos);
  EXPECT_FALSE(FitMohrCoulomb({1.0, 2.0}, {1.0}).ok());
}

std::vector<Vec3> FibonacciSphere(int n) {
  // Quasi-uniform directions: the fabric of an isotropic set, without sampling noise.
  std::vector<Vec3> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n;
    const double r = std::sqrt(1.0 - z * z);
    out.emplace_back(r * std::cos(golden * k), r * std::sin(golden * k), z);
  }
  return out;
}

TEST(Fabric, IsotropicSetHasNoAnisotropy) {
  const Fabric f = ComputeFabric(FibonacciSphere(20000));
  EXPECT_NEAR(f.tensor.trace(), 1.0, 1e-12);
  EXPECT_LT(f.anisotropy, 1e-3);
  EXPECT_LT(f.anisotropy_shear_plane, 1e-3);
  // Random directions: the anisotropy falls like 1/√N.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> random;
  for (int k = 0; k < 20000; ++k) random.push_back(Vec3(g(rng), g(rng), g(rng)).normalized());
  EXPECT_LT(ComputeFabric(random).anisotropy, 0.1);
}

TEST(Fabric, ParallelNormalsReachTheAnalyticMaximum) {
  const double theta = 30.0 * kDeg;
  const Vec3 n(std::cos(theta), 0.0, std::sin(theta));
  std::vector<Vec3> normals(50, n);
  for (size_t k = 0; k < normals.size(); k += 2) normals[k] = -n;  // sign carries no meaning
  const Fabric f = ComputeFabric(normals);
  EXPECT_NEAR(f.anisotropy, 7.5, 1e-12);  // 15/2 √(3/2 · 2/3)
  EXPECT_NEAR(f.anisotropy_shear_plane, 2.0, 1e-12);
  EXPECT_NEAR(f.principal_angle_shear_plane_deg, 30.0, 1e-9);
  EXPECT_NEAR(std::abs(f.principal_direction.dot(n)), 1.0, 1e-12);
  EXPECT_NEAR(f.eigenvalues[2], 1.0, 1e-12);
}

TEST(Fabric, TwoOrthogonalFamiliesHaveTheHandDerivedIntensity) {
  // Half along x, half along z: φ = diag(1/2, 0, 1/2), φ' = diag(1/6, −1/3, 1/6);
  // a = 15/2 √(3/2 · (1/36 + 1/9 + 1/36)) = 15/2 · 1/2 = 3.75; in the x–z plane isotropic.
  std::vector<Vec3> normals;
  for (int k = 0; k < 10; ++k) normals.push_back(k % 2 ? Vec3::UnitX() : Vec3::UnitZ());
  const Fabric f = ComputeFabric(normals);
  EXPECT_NEAR(f.anisotropy, 3.75, 1e-12);
  EXPECT_NEAR(f.anisotropy_shear_plane, 0.0, 1e-12);
}

TEST(RoseHistogram, BinsOrientationsModulo180Degrees) {
  const Vec3 sixty(std::cos(60.0 * kDeg), 0.0, std::sin(60.0 * kDeg));
  std::vector<Vec3> normals = {Vec3(1, 0, 0), Vec3(-1, 0, 0), sixty, -sixty, Vec3(0, 0, 1),
                               Vec3(0, 1, 0)};
  const RoseHistogram h = ComputeRoseHistogram(normals, {1, 3, 2, 2, 5, 7}, 4);
  ASSERT_EQ(h.fraction.size(), 4u);
  EXPECT_DOUBLE_EQ(h.bin_width_deg, 45.0);
  // θ = 0 (twice, one from −x), 60° (twice, one from the opposite sign), 90°; the normal along y has no in-plane direction.
  EXPECT_DOUBLE_EQ(h.fraction[0], 0.4);
  EXPECT_DOUBLE_EQ(h.fraction[1], 0.4);
  EXPECT_DOUBLE_EQ(h.fraction[2], 0.2);
  EXPECT_DOUBLE_EQ(h.fraction[3], 0.0);
  EXPECT_DOUBLE_EQ(h.mean_force[0], 2.0);
  EXPECT_DOUBLE_EQ(h.mean_force[2], 5.0);
}

ContactRecord Contact(Index bi, Index bj, double fn, double ft) {
  ContactRecord c;
  c.body_i = bi;
  c.body_j = bj;
  c.i = bi;
  c.j = bj;
  c.point = Vec3::Zero();
  c.normal = Vec3::UnitZ();
  c.normal_force = fn;
  c.tangential_force = Vec3(ft, 0, 0);
  c.overlap = 1e-6;
  return c;
}

TEST(StrongContacts, KeepsTheTopFractionByNormalForce) {
  std::vector<ContactRecord> c;
  for (int k = 1; k <= 10; ++k) c.push_back(Contact(0, 1, k, 0.0));
  const StrongContacts s = SelectStrongContacts(c, StrongContactCriterion::TopFraction(0.2));
  ASSERT_EQ(s.indices.size(), 2u);
  EXPECT_EQ(s.indices[0], 8u);
  EXPECT_EQ(s.indices[1], 9u);
  EXPECT_DOUBLE_EQ(s.threshold_force, 9.0);
  EXPECT_DOUBLE_EQ(s.mean_force, 5.5);
  EXPECT_EQ(StrongContactCriterion::TopFraction(0.2).Describe(), "top 20 % by normal force");
}

TEST(StrongContacts, AboveTheMeanKeepsTheForcesAboveTheMeanOnly) {
  // Forces 1, 1, 1, 5 (mean 2): only the 5 N contact; with 1..10 N (mean 5.5): 6..10 N, half of
  // them, where the top-20 % criterion keeps two.
  std::vector<ContactRecord> skewed = {Contact(0, 1, 1.0, 0.0), Contact(0, 2, 1.0, 0.0),
                                       Contact(1, 2, 1.0, 0.0), Contact(2, 3, 5.0, 0.0)};
  const StrongContacts a = SelectStrongContacts(skewed, StrongContactCriterion::AboveMeanForce());
  ASSERT_EQ(a.indices.size(), 1u);
  EXPECT_EQ(a.indices[0], 3u);
  EXPECT_DOUBLE_EQ(a.threshold_force, 2.0);
  EXPECT_DOUBLE_EQ(a.mean_force, 2.0);
  std::vector<ContactRecord> even;
  for (int k = 1; k <= 10; ++k) even.push_back(Contact(0, 1, k, 0.0));
  const StrongContacts b = SelectStrongContacts(even, StrongContactCriterion::AboveMeanForce());
  ASSERT_EQ(b.indices.size(), 5u);
  EXPECT_EQ(b.indices.front(), 5u);
  // Equal forces: none is above the mean.
  std::vector<ContactRecord> equal(4, Contact(0, 1, 3.0, 0.0));
  EXPECT_TRUE(SelectStrongContacts(equal, StrongContactCriterion::AboveMeanForce()).indices.empty());
  EXPECT_EQ(StrongContactCriterion::AboveMeanForce().Describe(), "normal force above the mean");
}

TEST(FrictionMobilisation, RatioOfTangentialToCoulombLimit) {
  // μ = 0.5: I_m = 0, 0.5, 1 (sliding), and 1.2 clamped to 1.
  std::vector<ContactRecord> c = {Contact(0, 1, 2.0, 0.0), Contact(0, 2, 2.0, 0.5),
                                  Contact(1, 2, 2.0, 1.0), Contact(2, 3, 1.0, 0.6)};
  const FrictionMobilisation m = ComputeFrictionMobilisation(c, {0.5, 0.5, 0.5, 0.5}, 4);
  EXPECT_EQ(m.count, 4);
  EXPECT_DOUBLE_EQ(m.mean, 0.625);
  EXPECT_DOUBLE_EQ(m.sliding_fraction, 0.5);
  EXPECT_DOUBLE_EQ(m.probability[0], 0.25);
  EXPECT_DOUBLE_EQ(m.probability[2], 0.25);
  EXPECT_DOUBLE_EQ(m.probability[3], 0.5);
  EXPECT_DOUBLE_EQ(m.density[3], 2.0);
  // Frictionless contacts have no I_m.
  EXPECT_EQ(ComputeFrictionMobilisation(c, {0, 0, 0, 0}, 4).count, 0);
}

TEST(CoordinationNumber, CountsBodyPairsOnceAndRemovesRattlers) {
  // Bodies 0–1 touch twice (two members of a clump pair), 1–2 once, 0–2 once; body 3 touches
  // only 2 (a rattler with one contact); body 4 touches nothing.
  std::vector<ContactRecord> c = {Contact(0, 1, 1, 0), Contact(1, 0, 1, 0), Contact(1, 2, 1, 0),
                                  Contact(0, 2, 1, 0), Contact(3, 2, 1, 0)};
  const CoordinationNumber z = ComputeCoordinationNumber(5, c);
  EXPECT_EQ(z.contacts, 4);
  EXPECT_DOUBLE_EQ(z.z, 8.0 / 5.0);
  EXPECT_EQ(z.rattlers, 2);
  EXPECT_DOUBLE_EQ(z.z_mechanical, (8.0 - 1.0) / 3.0);
}

TEST(VoidRatioAndInertialNumber, HandValues) {
  Bodies b;
  b.mass = {2600e-9, 2600e-9};
  EXPECT_DOUBLE_EQ(SolidVolume(b, 2600.0), 2e-9);
  EXPECT_DOUBLE_EQ(VoidRatio(3e-9, 2e-9), 0.5);
  EXPECT_DOUBLE_EQ(InertialNumber(2.0, 1e-3, 2600.0, 2600.0), 2e-3);
}

}  // namespace
}  // namespace graindem
