// OMCM sphere filling: the closed-form tangent sphere on a sphere, the paper's constraints,
// reproducibility, and the trend of Table 1 (more permissive parameters, smaller deviations).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/shape/clump.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/sh_mass_properties.h"
#include "engine/shape/sh_mesh.h"
#include "engine/shape/shape_template.h"
#include "engine/shape/sphere_filling.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

struct Surface {
  std::vector<Vec3> vertices, inward;
};

Surface SurfaceOf(const ShSurface& s, int level) {
  const ShMesh mesh = MeshShSurface(s, level).value();
  Surface out{mesh.mesh.vertices, {}};
  for (const Vec3& n : mesh.outward_normals) out.inward.push_back(-n);
  return out;
}

double EquivalentRadius(const ShSurface& s) {
  return std::cbrt(3 * ShMassProperties(s).volume / (4 * std::numbers::pi));
}

class SphereFillingOrder : public ::testing::TestWithParam<FillingOrder> {};

TEST_P(SphereFillingOrder, SphereGivesOneSphereOfItsRadius) {
  const double radius = 0.4e-3;
  const Surface s = SurfaceOf(testing::SphereSurface(radius), 3);
  SphereFillingParameters p;
  p.d_min = 0.05;
  p.r_min = 0.1;
  p.p_max = 1.0;
  p.order = GetParam();
  const auto r = FillWithSpheres(s.vertices, s.inward, radius, p);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->spheres.size(), 1u);
  // Every chord of a sphere gives r_B = |AB|²/(2 AB·n) = R exactly.
  EXPECT_NEAR(r->spheres[0].radius / radius, 1.0, 1e-12);
  EXPECT_LT(r->spheres[0].center.norm(), 1e-12 * radius);
  // All other start vertices lie on the first sphere (distance 0 < d_min): constraint (1).
  EXPECT_EQ(r->rejected_near_existing, r->sampled - 1);
}

INSTANTIATE_TEST_SUITE_P(Orders, SphereFillingOrder,
                         ::testing::Values(FillingOrder::kRandom, FillingOrder::kLargestFirst));

TEST(SphereFilling, TangentSphereTouchesTheNearestVertexAndStaysInside) {
  const auto surface = ReadNistShFile(testing::NistFile("00003"));
  ASSERT_TRUE(surface.ok());
  const Surface s = SurfaceOf(surface.value(), 4);
  const double r_eq = EquivalentRadius(surface.value());
  SphereFillingParameters p;
  p.d_min = 0.02;
  p.r_min = 0.05;
  p.p_max = 0.3;
  const auto r = FillWithSpheres(s.vertices, s.inward, r_eq, p);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_GT(r->spheres.size(), 3u);
  EXPECT_EQ(r->sampled, static_cast<int>(std::floor(0.3 * static_cast<double>(s.vertices.size()))));
  for (const Sphere& sphere : r->spheres) {
    EXPECT_GE(sphere.radius, 0.05 * r_eq);  // constraint (2)
    // No vertex strictly inside the sphere (it grew until it touched the first one), and at
    // least two on it (the start and the touching vertex).
    int on_surface = 0;
    for (const Vec3& v : s.vertices) {
      const double d = (v - sphere.center).norm() - sphere.radius;
      EXPECT_GT(d, -1e-9 * r_eq);
      if (std::abs(d) < 1e-9 * r_eq) ++on_surface;
    }
    EXPECT_GE(on_surface, 2);
  }
}

TEST(SphereFilling, IsReproducibleForASeedAndVariesWithIt) {
  const auto surface = ReadNistShFile(testing::NistFile("00008"));
  ASSERT_TRUE(surface.ok());
  const Surface s = SurfaceOf(surface.value(), 3);
  const double r_eq = EquivalentRadius(surface.value());
  SphereFillingParameters p;
  p.seed = 42;
  const auto a = FillWithSpheres(s.vertices, s.inward, r_eq, p);
  const auto b = FillWithSpheres(s.vertices, s.inward, r_eq, p);
  p.seed = 43;
  const auto c = FillWithSpheres(s.vertices, s.inward, r_eq, p);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->spheres.size(), b->spheres.size());
  for (size_t i = 0; i < a->spheres.size(); ++i) {
    EXPECT_EQ(a->spheres[i].center, b->spheres[i].center);
    EXPECT_EQ(a->spheres[i].radius, b->spheres[i].radius);
  }
  bool differs = a->spheres.size() != c->spheres.size();
  for (size_t i = 0; !differs && i < a->spheres.size(); ++i) differs = a->spheres[i].center != c->spheres[i].center;
  EXPECT_TRUE(differs);
}

TEST(SphereFilling, BadParametersAreRefused) {
  const Surface s = SurfaceOf(testing::SphereSurface(1.0), 2);
  SphereFillingParameters p;
  p.p_max = 0.0;
  EXPECT_FALSE(FillWithSpheres(s.vertices, s.inward, 1.0, p).ok());
  p.p_max = 1.5;
  EXPECT_FALSE(FillWithSpheres(s.vertices, s.inward, 1.0, p).ok());
  p = {};
  p.r_min = 2.0;  // larger than the particle
  const auto none = FillWithSpheres(s.vertices, s.inward, 1.0, p);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("no sphere"), std::string::npos);
  EXPECT_FALSE(FillWithSpheres(s.vertices, {}, 1.0, {}).ok());
}

TEST(SphereFilling, MorePermissiveParametersNeverRaiseTheDeviationOnRealSand) {
  // Three parameter sets from strict to permissive, as the paper's Table 1: the mean |δV| and
  // mean PMI deviation over the particles fall while the sphere count rises.
  const SphereFillingParameters sets[3] = {{0.20, 0.40, 0.05, 1, FillingOrder::kRandom, 0},
                                           {0.10, 0.25, 0.20, 1, FillingOrder::kRandom, 0},
                                           {0.03, 0.10, 0.60, 1, FillingOrder::kRandom, 0}};
  double mean_volume[3] = {0, 0, 0}, mean_pmi[3] = {0, 0, 0}, mean_count[3] = {0, 0, 0};
  const char* particles[] = {"00003", "00009", "00012", "00019", "00028"};
  for (const char* id : particles) {
    const auto surface = ReadNistShFile(testing::NistFile(id));
    ASSERT_TRUE(surface.ok());
    for (int k = 0; k < 3; ++k) {
      ShapeTemplateOptions o;
      o.mesh_level = 3;
      o.method = FillingMethod::kPaper;
      o.filling = sets[k];
      o.clump_sampling.points_per_replica = 4096;
      o.paper_monte_carlo.points_per_replica = 1000;
      const auto t = BuildShapeTemplate(surface.value(), id, id, o);
      ASSERT_TRUE(t.ok()) << t.status().message();
      mean_volume[k] += std::abs(t->accuracy.volume_deviation) / 5;
      mean_pmi[k] += t->accuracy.mean_moment_deviation / 5;
      mean_count[k] += static_cast<double>(t->spheres.size()) / 5;
    }
  }
  for (int k = 1; k < 3; ++k) {
    EXPECT_LE(mean_volume[k], mean_volume[k - 1]) << "set " << k;
    EXPECT_LE(mean_pmi[k], mean_pmi[k - 1]) << "set " << k;
    EXPECT_GE(mean_count[k], mean_count[k - 1]) << "set " << k;
  }
}

}  // namespace
}  // namespace graindem
