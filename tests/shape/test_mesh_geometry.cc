// Exact mesh integrals against closed-form values (cube, tetrahedron), icosphere topology and
// the convex hull.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/geometry/convex_hull.h"
#include "engine/geometry/icosphere.h"
#include "engine/geometry/mesh_mass_properties.h"

namespace graindem {
namespace {

// Axis-aligned box [0,a]×[0,b]×[0,c] as 12 outward triangles.
TriangleMesh Box(double a, double b, double c, const Vec3& offset) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(offset + Vec3((i & 1) ? a : 0, (i & 2) ? b : 0, (i & 4) ? c : 0));
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

double RelativeError(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

TEST(MeshMassProperties, BoxMatchesClosedForm) {
  const double a = 2.0, b = 3.0, c = 5.0;
  const Vec3 offset(10.0, -4.0, 7.0);
  const TriangleMesh box = Box(a, b, c, offset);
  ASSERT_EQ(DescribeWatertightnessDefect(box), "");
  const MassProperties p = MeshMassProperties(box);
  const double v = a * b * c;
  EXPECT_LT(RelativeError(p.volume, v), 1e-12);
  EXPECT_LT((p.centroid - (offset + Vec3(a, b, c) / 2)).norm() / offset.norm(), 1e-12);
  // Solid cuboid about its centre: I_xx = V (b² + c²)/12, no products of inertia.
  EXPECT_LT(RelativeError(p.inertia(0, 0), v * (b * b + c * c) / 12), 1e-12);
  EXPECT_LT(RelativeError(p.inertia(1, 1), v * (a * a + c * c) / 12), 1e-12);
  EXPECT_LT(RelativeError(p.inertia(2, 2), v * (a * a + b * b) / 12), 1e-12);
  EXPECT_LT(std::abs(p.inertia(0, 1)) + std::abs(p.inertia(0, 2)) + std::abs(p.inertia(1, 2)),
            1e-12 * p.inertia(2, 2));
}

TEST(MeshMassProperties, TetrahedronMatchesClosedForm) {
  // Right tetrahedron (0, a e_x, b e_y, c e_z): V = abc/6, centroid (a,b,c)/4, and about the
  // origin ∫x² dV = V a²/10, ∫xy dV = V ab/20.
  const double a = 1.5, b = 2.0, c = 0.7;
  TriangleMesh t;
  t.vertices = {Vec3::Zero(), Vec3(a, 0, 0), Vec3(0, b, 0), Vec3(0, 0, c)};
  t.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  ASSERT_EQ(DescribeWatertightnessDefect(t), "");
  const MassProperties p = MeshMassProperties(t);
  const double v = a * b * c / 6;
  EXPECT_LT(RelativeError(p.volume, v), 1e-12);
  EXPECT_LT((p.centroid - Vec3(a, b, c) / 4).norm(), 1e-12);
  const Vec3 g = Vec3(a, b, c) / 4;
  const Vec3 sq(a * a, b * b, c * c);
  auto central = [&](int i, int j) {
    const double raw = i == j ? v * sq[i] / 10 : v * std::sqrt(sq[i] * sq[j]) / 20;
    return raw - v * g[i] * g[j];
  };
  EXPECT_LT(RelativeError(p.inertia(0, 0), central(1, 1) + central(2, 2)), 1e-12);
  EXPECT_LT(RelativeError(p.inertia(1, 1), central(0, 0) + central(2, 2)), 1e-12);
  EXPECT_LT(RelativeError(p.inertia(2, 2), central(0, 0) + central(1, 1)), 1e-12);
  EXPECT_LT(RelativeError(p.inertia(0, 1), -central(0, 1)), 1e-12);
  EXPECT_LT(RelativeError(p.inertia(0, 2), -central(0, 2)), 1e-12);
  EXPECT_LT(RelativeError(p.inertia(1, 2), -central(1, 2)), 1e-12);
}

TEST(MeshGeometry, WatertightnessDefectsAreNamed) {
  TriangleMesh box = Box(1, 1, 1, Vec3::Zero());
  TriangleMesh holed = box;
  holed.triangles.pop_back();
  EXPECT_NE(DescribeWatertightnessDefect(holed).find("hole"), std::string::npos);
  TriangleMesh flipped = box;
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_NE(DescribeWatertightnessDefect(flipped), "");
}

TEST(Icosphere, IsClosedWithExpectedCountsAndConvergesToTheSphere) {
  for (int level = 0; level <= 5; ++level) {
    const TriangleMesh m = MakeUnitIcosphere(level);
    const double four_l = std::pow(4.0, level);
    EXPECT_EQ(m.vertices.size(), static_cast<size_t>(10 * four_l + 2));
    EXPECT_EQ(m.triangles.size(), static_cast<size_t>(20 * four_l));
    EXPECT_EQ(DescribeWatertightnessDefect(m), "") << "level " << level;
    EXPECT_GT(MeshMassProperties(m).volume, 0.0) << "triangles must face outwards";
  }
  // Inscribed polyhedron: volume below 4π/3, error shrinking ~4× per level.
  const double v4 = MeshMassProperties(MakeUnitIcosphere(4)).volume;
  const double v5 = MeshMassProperties(MakeUnitIcosphere(5)).volume;
  const double exact = 4.0 * std::numbers::pi / 3.0;
  EXPECT_LT(v4, exact);
  EXPECT_NEAR((exact - v4) / (exact - v5), 4.0, 0.2);
}

TEST(ConvexHull, CubeCornersWithInteriorPointsGiveTheCube) {
  std::vector<Vec3> points;
  for (int i = 0; i < 8; ++i) points.push_back(Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (int i = 0; i < 200; ++i) points.push_back(Vec3(u(random), u(random), u(random)));
  auto hull = ConvexHull(points);
  ASSERT_TRUE(hull.ok()) << hull.status().message();
  EXPECT_EQ(DescribeWatertightnessDefect(hull.value()), "");
  EXPECT_NEAR(MeshMassProperties(hull.value()).volume, 1.0, 1e-12);
}

TEST(ConvexHull, SpherePointsGiveTheInscribedPolyhedron) {
  const TriangleMesh ico = MakeUnitIcosphere(3);
  auto hull = ConvexHull(ico.vertices);
  ASSERT_TRUE(hull.ok());
  EXPECT_EQ(DescribeWatertightnessDefect(hull.value()), "");
  EXPECT_NEAR(MeshMassProperties(hull.value()).volume / MeshMassProperties(ico).volume, 1.0, 1e-10);
}

TEST(ConvexHull, DegenerateInputIsAnError) {
  EXPECT_FALSE(ConvexHull({Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()}).ok());
  const auto planar = ConvexHull({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(2, 3, 0)});
  ASSERT_FALSE(planar.ok());
  EXPECT_NE(planar.status().message().find("plane"), std::string::npos);
}

}  // namespace
}  // namespace graindem
