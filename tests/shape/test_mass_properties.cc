// Mass properties of SH particles by exact quadrature, and the sampled estimators: the
// paper's Monte Carlo (eqs. 4–7) with an error that shrinks like 1/√N and an honest error
// estimate, and randomised quasi-Monte Carlo that beats it at equal N.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/geometry/mesh_mass_properties.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/sampled_mass_properties.h"
#include "engine/shape/sh_mass_properties.h"
#include "engine/shape/sh_mesh.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

const double kPi = std::numbers::pi;

// Unit sphere in the box [−1, 1]³: inside share p = π/6.
double SphereVolumeEstimate(SamplingMethod method, std::int64_t n, int replicas, std::uint64_t seed,
                            double* reported_error) {
  Aabb box;
  box.Extend(Vec3::Zero(), 1.0);
  SamplingOptions o{method, n / replicas, replicas, seed};
  const SampledMassProperties s =
      SampleMassProperties(box, [](const Vec3& p) { return p.squaredNorm() <= 1.0; }, o);
  if (reported_error) *reported_error = s.volume_error;
  return s.estimate.volume;
}

TEST(MonteCarlo, VolumeErrorShrinksAsOneOverSqrtN) {
  const double exact = 4.0 * kPi / 3.0, p = kPi / 6.0;
  const int seeds = 48;
  double rms[2] = {0, 0}, reported[2] = {0, 0};
  const std::int64_t sizes[2] = {2000, 32000};
  for (int k = 0; k < 2; ++k) {
    for (int s = 0; s < seeds; ++s) {
      double err = 0;
      const double v = SphereVolumeEstimate(SamplingMethod::kMonteCarlo, sizes[k], 4, 100 + s, &err);
      rms[k] += (v - exact) * (v - exact) / seeds;
      reported[k] += err / seeds;
    }
    rms[k] = std::sqrt(rms[k]);
    // Binomial theory for eq. 4: σ_V = V_box √(p(1−p)/N). With 48 runs the sample RMS is
    // within ±30% of σ at about 3 standard deviations.
    const double sigma = 8.0 * std::sqrt(p * (1 - p) / static_cast<double>(sizes[k]));
    EXPECT_NEAR(rms[k] / sigma, 1.0, 0.3) << "N = " << sizes[k];
    // The replica-based estimate (4 replicas, so noisy per run) agrees on average; its mean is
    // biased low by c4(3 dof) ≈ 0.92.
    EXPECT_NEAR(reported[k] / sigma, 0.92, 0.2) << "N = " << sizes[k];
  }
  // 16× the points: 4× smaller error (ratio of two ±15% estimates, so ±40% at 3σ).
  EXPECT_NEAR(rms[0] / rms[1], 4.0, 1.6);
}

TEST(MonteCarlo, InertiaAndCentroidOfABoxOffsetSphereFollowEqs5To7) {
  // Sphere of radius 0.5 centred at (0.1, −0.2, 0.3), sampled in a larger box.
  const Vec3 c(0.1, -0.2, 0.3);
  Aabb box;
  box.Extend(c, 0.6);
  SamplingOptions o{SamplingMethod::kMonteCarlo, 50000, 8, 5};
  const SampledMassProperties s =
      SampleMassProperties(box, [&c](const Vec3& q) { return (q - c).squaredNorm() <= 0.25; }, o);
  const double v = 4.0 * kPi / 3.0 * 0.125;
  const double i = 0.4 * v * 0.25;  // 2/5 m r², per unit density
  EXPECT_NEAR(s.estimate.volume, v, 5 * s.volume_error);
  EXPECT_LT((s.estimate.centroid - c).norm(), 5 * std::sqrt(3.0) * s.centroid_error);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.principal.moments[k], i, 5 * s.principal_moment_error[k] + 0.01 * i);
  EXPECT_EQ(s.points, 400000);
  EXPECT_NEAR(static_cast<double>(s.inside) / static_cast<double>(s.points), v / box.volume(), 0.01);
}

TEST(QuasiMonteCarlo, ConvergesFasterThanMonteCarloAndReportsItsError) {
  const double exact = 4.0 * kPi / 3.0, p = kPi / 6.0;
  // Randomly shifted Sobol points integrate the indicator of a smooth 3D solid with an error
  // ∝ N^{-2/3} (variance N^{-1-1/d}), against Monte Carlo's N^{-1/2}: 16× the points cut the
  // error by 16^{2/3} ≈ 6.3 instead of 4. Averaged over seeds to steady the ratio.
  double rms[2] = {0, 0}, reported[2] = {0, 0};
  const std::int64_t sizes[2] = {1 << 12, 1 << 16};
  const int seeds = 40;
  for (int k = 0; k < 2; ++k) {
    for (int s = 0; s < seeds; ++s) {
      double err = 0;
      const double v = SphereVolumeEstimate(SamplingMethod::kQuasiMonteCarlo, sizes[k], 16, 40 + s, &err);
      rms[k] += (v - exact) * (v - exact) / seeds;
      reported[k] += err / seeds;
    }
    rms[k] = std::sqrt(rms[k]);
    const double mc_sigma = 8.0 * std::sqrt(p * (1 - p) / static_cast<double>(sizes[k]));
    EXPECT_LT(rms[k], 0.5 * mc_sigma) << "N = " << sizes[k];
    // The replica error estimate matches the observed scatter.
    EXPECT_NEAR(rms[k] / reported[k], 1.0, 0.5) << "N = " << sizes[k] << " rms " << rms[k] << " reported " << reported[k] << " mc " << mc_sigma;
  }
  EXPECT_GT(reported[0] / reported[1], 5.0);
  // Same seed, same answer.
  EXPECT_EQ(SphereVolumeEstimate(SamplingMethod::kQuasiMonteCarlo, 4096, 16, 3, nullptr),
            SphereVolumeEstimate(SamplingMethod::kQuasiMonteCarlo, 4096, 16, 3, nullptr));
}

TEST(SobolSequence, FirstPointsAreTheKnownOnes) {
  SobolSequence3 s;
  const double expected[5][3] = {{0, 0, 0}, {0.5, 0.5, 0.5}, {0.75, 0.25, 0.25}, {0.25, 0.75, 0.75},
                                 {0.375, 0.375, 0.625}};
  for (const auto& e : expected) {
    const auto x = s.Next();
    for (int d = 0; d < 3; ++d) EXPECT_DOUBLE_EQ(x[d], e[d]);
  }
}

TEST(ShMassProperties, QuadratureMatchesTheFineMeshOfARealParticle) {
  const auto surface = ReadNistShFile(testing::NistFile("00025"));
  ASSERT_TRUE(surface.ok());
  const MassProperties q = ShMassProperties(surface.value());
  // The inscribed mesh converges to the exact value from below as h²: extrapolate from levels
  // 5 and 6 (Richardson) and compare.
  const MassProperties m5 = MeshMassProperties(MeshShSurface(surface.value(), 5)->mesh);
  const MassProperties m6 = MeshMassProperties(MeshShSurface(surface.value(), 6)->mesh);
  const double v_extrapolated = (4 * m6.volume - m5.volume) / 3;
  EXPECT_NEAR(v_extrapolated / q.volume, 1.0, 2e-5);
  EXPECT_LT(m6.volume, q.volume);
  const Mat3 i_extrapolated = (4 * m6.inertia - m5.inertia) / 3;
  EXPECT_LT((i_extrapolated - q.inertia).norm() / q.inertia.norm(), 5e-5);
  EXPECT_LT((m6.centroid - q.centroid).norm(), 1e-4 * std::cbrt(q.volume));
}

TEST(ShMassProperties, PrincipalFrameIsARotationThatDiagonalises) {
  const auto surface = ReadNistShFile(testing::NistFile("00027"));
  ASSERT_TRUE(surface.ok());
  const MassProperties q = ShMassProperties(surface.value());
  const PrincipalFrame f = ComputePrincipalFrame(q.inertia);
  EXPECT_NEAR(f.axes.determinant(), 1.0, 1e-12);
  EXPECT_LE(f.moments[0], f.moments[1]);
  EXPECT_LE(f.moments[1], f.moments[2]);
  const Mat3 diag = f.axes.transpose() * q.inertia * f.axes;
  EXPECT_LT((diag - Mat3(f.moments.asDiagonal())).norm(), 1e-12 * f.moments.norm());
  // Triangle inequality of principal moments of any solid.
  EXPECT_LE(f.moments[2], f.moments[0] + f.moments[1]);
}

TEST(ShMassProperties, SphereAreaIsExact) {
  const ShSurface s = testing::SphereSurface(2.0);
  EXPECT_NEAR(ShSurfaceArea(s) / (4 * kPi * 4.0), 1.0, 1e-13);
  EXPECT_NEAR(ShMassProperties(s).volume / (4 * kPi * 8.0 / 3.0), 1.0, 1e-13);
}

}  // namespace
}  // namespace graindem
