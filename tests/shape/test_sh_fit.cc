// Least-squares SH fit: analytic sphere and ellipsoid reproduced (volume and inertia within
// 0.5% through the level-4 mesh, far better by quadrature), and every bad-input path reports
// what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/geometry/mesh_mass_properties.h"
#include "engine/shape/sh_fit.h"
#include "engine/shape/sh_mass_properties.h"
#include "engine/shape/sh_mesh.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

using testing::EllipsoidPoints;

void ExpectEllipsoidMassProperties(const MassProperties& p, const Vec3& semi, const Vec3& center,
                                   double tolerance, const char* what) {
  const double v = 4.0 / 3.0 * std::numbers::pi * semi.prod();
  EXPECT_NEAR(p.volume / v, 1.0, tolerance) << what;
  EXPECT_LT((p.centroid - center).norm(), tolerance * semi.maxCoeff()) << what;
  const Vec3 sq = semi.cwiseAbs2();
  // Solid ellipsoid: I_xx = V (b² + c²)/5.
  const Vec3 exact(v * (sq.y() + sq.z()) / 5, v * (sq.x() + sq.z()) / 5, v * (sq.x() + sq.y()) / 5);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.inertia(k, k) / exact[k], 1.0, tolerance) << what << " I" << k;
  EXPECT_LT(std::abs(p.inertia(0, 1)) + std::abs(p.inertia(0, 2)) + std::abs(p.inertia(1, 2)),
            tolerance * exact.minCoeff()) << what;
}

TEST(ShFit, SphereIsRecoveredExactly) {
  const double radius = 0.7e-3;
  const Vec3 center(1e-3, 2e-3, -0.5e-3);
  const auto fit = FitShSurface(EllipsoidPoints(Vec3::Constant(radius), center, 4));
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  EXPECT_LT((fit->center - center).norm(), 1e-15);
  EXPECT_NEAR(fit->surface.coefficients()[0], radius * std::sqrt(4 * std::numbers::pi), 1e-15);
  EXPECT_LT(fit->surface.coefficients().tail(255).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(fit->condition_estimate, 10.0);
  EXPECT_DOUBLE_EQ(fit->direction_coverage, 1.0);
  for (int level : {4, 5}) {
    const auto mesh = MeshShSurface(fit->surface, level);
    ASSERT_TRUE(mesh.ok());
    EXPECT_EQ(DescribeWatertightnessDefect(mesh->mesh), "");
    ExpectEllipsoidMassProperties(MeshMassProperties(mesh->mesh), Vec3::Constant(radius), Vec3::Zero(),
                                  0.005, "sphere mesh");
  }
  ExpectEllipsoidMassProperties(ShMassProperties(fit->surface), Vec3::Constant(radius), Vec3::Zero(),
                                1e-12, "sphere quadrature");
}

TEST(ShFit, EllipsoidVolumeAndInertiaWithinHalfAPercent) {
  // Sand-like proportions (elongation 0.89, flatness 0.88), off-centre.
  const Vec3 semi(0.9e-3, 0.8e-3, 0.7e-3);
  const Vec3 center(0.3e-3, -0.2e-3, 0.1e-3);
  const auto fit = FitShSurface(EllipsoidPoints(semi, center, 5));
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  EXPECT_LT((fit->center - center).norm(), 1e-15);
  EXPECT_LT(fit->rms_residual, 1e-3 * semi.minCoeff());
  for (int level : {4, 5}) {
    const auto mesh = MeshShSurface(fit->surface, level);
    ASSERT_TRUE(mesh.ok());
    ExpectEllipsoidMassProperties(MeshMassProperties(mesh->mesh), semi, Vec3::Zero(), 0.005, "ellipsoid mesh");
  }
  // Quadrature of the degree-15 expansion: limited only by the truncation of the ellipsoid.
  ExpectEllipsoidMassProperties(ShMassProperties(fit->surface), semi, Vec3::Zero(), 1e-5, "ellipsoid quadrature");
}

TEST(ShFit, ElongatedEllipsoidMeshConvergesQuadratically) {
  // 1 : 0.8 : 0.6. The inscribed mesh loses volume ∝ h² (h the edge length), so each level
  // cuts the error about 4×; level 4 is at the 0.5% edge for this shape (inertia 0.52%),
  // level 5 well inside.
  const Vec3 semi(1.0e-3, 0.8e-3, 0.6e-3);
  const auto fit = FitShSurface(EllipsoidPoints(semi, Vec3::Zero(), 5));
  ASSERT_TRUE(fit.ok());
  const double exact = 4.0 / 3.0 * std::numbers::pi * semi.prod();
  double previous = 0;
  for (int level : {3, 4, 5}) {
    const auto mesh = MeshShSurface(fit->surface, level);
    ASSERT_TRUE(mesh.ok());
    const double error = 1.0 - MeshMassProperties(mesh->mesh).volume / exact;
    EXPECT_GT(error, 0.0) << "an inscribed polyhedron is smaller than the solid";
    if (previous > 0) {
      EXPECT_NEAR(previous / error, 4.0, 0.3) << "level " << level;
    }
    previous = error;
  }
  ExpectEllipsoidMassProperties(MeshMassProperties(MeshShSurface(fit->surface, 5)->mesh), semi,
                                Vec3::Zero(), 0.005, "elongated ellipsoid, level 5");
  ExpectEllipsoidMassProperties(ShMassProperties(fit->surface), semi, Vec3::Zero(), 1e-4,
                                "elongated ellipsoid quadrature");
}

TEST(ShFit, FewerPointsThanUnknownsIsAnError) {
  const auto fit = FitShSurface(EllipsoidPoints(Vec3::Ones(), Vec3::Zero(), 2));  // 162 points
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(fit.status().message().find("fewer points than unknowns"), std::string::npos)
      << fit.status().message();
  ShFitOptions low;
  low.degree = 8;  // 81 unknowns: the same points suffice
  EXPECT_TRUE(FitShSurface(EllipsoidPoints(Vec3::Ones(), Vec3::Zero(), 2), low).ok());
}

TEST(ShFit, EmptyAndNonFiniteInputIsAnError) {
  const auto empty = FitShSurface({});
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.status().message().find("no surface points"), std::string::npos);
  std::vector<Vec3> points = EllipsoidPoints(Vec3::Ones(), Vec3::Zero(), 4);
  points[17].y() = std::nan("");
  const auto nan = FitShSurface(points);
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.status().message().find("point 17 is not finite"), std::string::npos) << nan.status().message();
}

TEST(ShFit, PointsOnOneSideOnlyAreReportedAsBadlySpread) {
  std::vector<Vec3> cap;
  for (const Vec3& u : MakeUnitIcosphere(5).vertices) {
    if (u.z() > 0.3) cap.push_back(u);
  }
  ShFitOptions options;
  options.center = Vec3::Zero();
  const auto fit = FitShSurface(cap, options);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(fit.status().message().find("unevenly spread"), std::string::npos) << fit.status().message();
}

TEST(ShFit, NonStarShapedPointsAreRefused) {
  // A hollow shell: every ray from the centre crosses the outer and the inner surface.
  std::vector<Vec3> shell;
  for (const Vec3& u : MakeUnitIcosphere(4).vertices) {
    shell.push_back(u);
    shell.push_back(0.5 * u);
  }
  ShFitOptions options;
  options.center = Vec3::Zero();
  const auto fit = FitShSurface(shell, options);
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.status().message().find("not star-shaped"), std::string::npos) << fit.status().message();
  // A strongly elongated but star-shaped body passes the check.
  EXPECT_EQ(CountMultiplyCrossedDirections(EllipsoidPoints(Vec3(3, 1, 0.5), Vec3::Zero(), 5), Vec3::Zero()), 0);
}

TEST(ShMesh, NegativeRadiusIsReportedAsNotStarShaped) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(sh::CoefficientCount(2));
  c[sh::CoefficientIndex(0, 0)] = 1.0;
  c[sh::CoefficientIndex(2, 0)] = 1.5;  // r = 0.28 + 0.47(3z² − 1): negative at the equator
  const auto mesh = MeshShSurface(ShSurface::Create(2, c).value(), 3);
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(mesh.status().message().find("not star-shaped"), std::string::npos) << mesh.status().message();
  EXPECT_NE(mesh.status().message().find("θ = 90.0°"), std::string::npos) << mesh.status().message();
}

TEST(ShMesh, AnalyticNormalsAgreeWithTheMesh) {
  const Vec3 semi(1.0, 0.7, 0.5);
  const auto fit = FitShSurface(EllipsoidPoints(semi, Vec3::Zero(), 5));
  ASSERT_TRUE(fit.ok());
  const auto mesh = MeshShSurface(fit->surface, 4);
  ASSERT_TRUE(mesh.ok());
  const std::vector<Vec3> area_weighted = AreaWeightedVertexNormals(mesh->mesh);
  double worst = 0;
  for (size_t i = 0; i < area_weighted.size(); ++i) {
    worst = std::max(worst, (area_weighted[i] - mesh->outward_normals[i]).norm());
    // The ellipsoid's true normal is ∇(x²/a² + …) ∝ x/a².
    const Vec3 x = mesh->mesh.vertices[i];
    const Vec3 exact = (x.array() / semi.array().square()).matrix().normalized();
    EXPECT_LT((mesh->outward_normals[i] - exact).norm(), 2e-3);
  }
  EXPECT_LT(worst, 0.03);
}

}  // namespace
}  // namespace graindem
