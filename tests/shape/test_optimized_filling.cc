// The optimised sphere filling (engine/shape/optimized_filling.h) on analytic shapes, judged by
// measures independent of the generator: the clump's quasi-Monte Carlo volume and principal
// moments against the exact ones of the polyhedron it fills, and the fidelity figures of
// engine/shape/clump_fidelity.h against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "engine/geometry/icosphere.h"
#include "engine/geometry/mesh_mass_properties.h"
#include "engine/io/template_library.h"
#include "engine/shape/clump_fidelity.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/optimized_filling.h"
#include "engine/shape/sh_mesh.h"
#include "engine/shape/shape_template.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

// A star-shaped solid as the icosphere (level 4) pushed out to r(u)·u: closed and outward
// oriented, like an SH mesh.
template <class Radius>
TriangleMesh RadialMesh(const Radius& radius) {
  TriangleMesh m = MakeUnitIcosphere(4);
  for (Vec3& v : m.vertices) v = radius(v) * v;
  return m;
}

// Capsule: a cylinder of radius a and half-length l along z with hemispherical caps.
double CapsuleRadius(const Vec3& u, double a, double l) {
  // Cylinder part: |u_xy| r = a with |u_z| r ≤ l; otherwise the cap |r u − (0, 0, ±l)| = a.
  const double rho = std::hypot(u.x(), u.y());
  if (rho > 0 && std::abs(u.z()) * a / rho <= l) return a / rho;
  const double z = std::abs(u.z());
  // r² − 2 r z l + l² − a² = 0, the larger root.
  return z * l + std::sqrt(z * z * l * l - l * l + a * a);
}

struct Judged {
  int spheres = 0;
  double volume = 0.0;   // |δV|
  double moments = 0.0;  // mean |δI|
  double error = 0.0;    // standard errors of both, added
};

Judged Judge(const TriangleMesh& mesh, const std::vector<Sphere>& spheres) {
  const MassProperties exact = MeshMassProperties(mesh);
  const PrincipalFrame frame = ComputePrincipalFrame(exact.inertia);
  const SampledMassProperties clump =
      ClumpMassProperties(spheres, {SamplingMethod::kQuasiMonteCarlo, 1 << 13, 16, 7});
  const ClumpAccuracy a = CompareClumpWithParticle(clump, exact, frame);
  return {static_cast<int>(spheres.size()), std::abs(a.volume_deviation), a.mean_moment_deviation,
          a.volume_deviation_error + a.mean_moment_deviation_error};
}

double EquivalentRadius(const TriangleMesh& mesh) {
  return std::cbrt(3.0 * MeshMassProperties(mesh).volume / (4.0 * std::numbers::pi));
}

OptimizedFillingParameters Quick() {
  OptimizedFillingParameters p;
  p.voxels_per_radius = 12;
  p.iterations = 100;
  return p;
}

TEST(OptimizedFilling, SphereGivesOneSphere) {
  // Through the whole pipeline with the defaults (at most 30 spheres, no target accuracy).
  const double radius = 1e-3;
  auto t = BuildShapeTemplate(testing::SphereSurface(radius), "ball", "analytic");
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_EQ(t->method, FillingMethod::kOptimized);
  ASSERT_EQ(t->spheres.size(), 1u);
  EXPECT_NEAR(t->spheres[0].radius, radius, 0.01 * radius);
  EXPECT_LT(t->spheres[0].center.norm(), 0.01 * radius);
  EXPECT_LT(std::abs(t->accuracy.volume_deviation), 0.02);
  EXPECT_LT(t->accuracy.mean_moment_deviation, 0.03);
  EXPECT_GT(t->fidelity.iou, 0.97);
  EXPECT_LT(t->fidelity.grain_to_clump, 0.03);
  EXPECT_LT(t->fidelity.clump_to_grain, 0.03);
}

TEST(OptimizedFilling, EllipsoidReachesTheTargetWithFewSpheres) {
  const Vec3 axes(2e-3, 1.2e-3, 1e-3);
  const TriangleMesh mesh =
      RadialMesh([&](const Vec3& u) { return testing::EllipsoidRadius(u, axes); });
  OptimizedFillingParameters p = Quick();
  p.target_volume_deviation = 0.05;
  p.target_moment_deviation = 0.06;
  auto filled = FillOptimized(mesh, EquivalentRadius(mesh), p);
  ASSERT_TRUE(filled.ok()) << filled.status().message();
  const Judged j = Judge(mesh, filled->spheres);
  ::testing::Test::RecordProperty("spheres", j.spheres);
  // An ellipsoid of aspect 2 : 1.2 : 1 needs a handful of overlapping spheres along its axis
  // (7 with these settings); one sphere is far from it, and 10 is the most it may take.
  EXPECT_GE(j.spheres, 3);
  EXPECT_LE(j.spheres, 10);
  EXPECT_LT(j.volume, 0.05 + 3 * j.error);
  EXPECT_LT(j.moments, 0.06 + 3 * j.error);
}

TEST(OptimizedFilling, CapsuleReachesTheTargetWithSpheresAlongItsAxis) {
  const double a = 1e-3, l = 1.5e-3;
  const TriangleMesh mesh = RadialMesh([&](const Vec3& u) { return CapsuleRadius(u, a, l); });
  OptimizedFillingParameters p = Quick();
  p.target_volume_deviation = 0.05;
  p.target_moment_deviation = 0.06;
  auto filled = FillOptimized(mesh, EquivalentRadius(mesh), p);
  ASSERT_TRUE(filled.ok()) << filled.status().message();
  const Judged j = Judge(mesh, filled->spheres);
  ::testing::Test::RecordProperty("spheres", j.spheres);
  // Two caps and a cylinder of length 1.5 diameters: the caps' spheres and one or two between
  // (3 with these settings).
  EXPECT_GE(j.spheres, 2);
  EXPECT_LE(j.spheres, 6);
  EXPECT_LT(j.volume, 0.05 + 3 * j.error);
  EXPECT_LT(j.moments, 0.06 + 3 * j.error);
  for (const Sphere& s : filled->spheres) {
    // Members sit on the axis and are about as wide as the capsule.
    EXPECT_LT(std::hypot(s.center.x(), s.center.y()), 0.1 * a);
    EXPECT_GT(s.radius, 0.7 * a);
  }
}

TEST(OptimizedFilling, MoreSpheresNeverWorsenTheDeviationBeyondNoise) {
  auto surface = ReadNistShFile(testing::NistFile("00010"));
  ASSERT_TRUE(surface.ok());
  auto mesh = MeshShSurface(surface.value(), 4);
  ASSERT_TRUE(mesh.ok());
  const double r_eq = EquivalentRadius(mesh->mesh);
  Judged previous;
  for (int n : {4, 8, 16, 32}) {
    OptimizedFillingParameters p = Quick();
    p.max_spheres = n;
    auto filled = FillOptimized(mesh->mesh, r_eq, p);
    ASSERT_TRUE(filled.ok()) << filled.status().message();
    const Judged j = Judge(mesh->mesh, filled->spheres);
    EXPECT_LE(j.spheres, n);
    if (n > 4) {
      // Each deviation may only rise by sampling noise (3 standard errors) plus 0.5 %.
      EXPECT_LE(j.volume, previous.volume + 3 * (j.error + previous.error) + 0.005)
          << n << " spheres";
      EXPECT_LE(j.moments, previous.moments + 3 * (j.error + previous.error) + 0.005)
          << n << " spheres";
    }
    previous = j;
  }
  // And at 32 members the grain is matched to within the targets.
  EXPECT_LT(previous.volume, 0.05);
  EXPECT_LT(previous.moments, 0.06);
}

TEST(OptimizedFilling, SameSeedSameSpheresOtherSeedEquallyGood) {
  const Vec3 axes(1.6e-3, 1.1e-3, 0.8e-3);
  const TriangleMesh mesh =
      RadialMesh([&](const Vec3& u) { return testing::EllipsoidRadius(u, axes); });
  const double r_eq = EquivalentRadius(mesh);
  OptimizedFillingParameters p = Quick();
  p.max_spheres = 10;
  auto a = FillOptimized(mesh, r_eq, p);
  auto b = FillOptimized(mesh, r_eq, p);
  p.seed = 2;
  auto c = FillOptimized(mesh, r_eq, p);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->spheres.size(), b->spheres.size());
  for (size_t i = 0; i < a->spheres.size(); ++i) {
    EXPECT_EQ(a->spheres[i].center, b->spheres[i].center);
    EXPECT_EQ(a->spheres[i].radius, b->spheres[i].radius);
  }
  bool differs = a->spheres.size() != c->spheres.size();
  for (size_t i = 0; !differs && i < a->spheres.size(); ++i)
    differs = a->spheres[i].center != c->spheres[i].center;
  EXPECT_TRUE(differs) << "the seed shifts the voxel grid";
  const Judged ja = Judge(mesh, a->spheres), jc = Judge(mesh, c->spheres);
  EXPECT_NEAR(ja.volume, jc.volume, 0.03);
  EXPECT_NEAR(ja.moments, jc.moments, 0.03);
}

TEST(OptimizedFilling, BadLimitsAreErrorsNamingTheField) {
  const TriangleMesh mesh = RadialMesh([](const Vec3&) { return 1e-3; });
  struct Case {
    void (*set)(OptimizedFillingParameters&);
    const char* field;
  };
  const Case cases[] = {
      {[](OptimizedFillingParameters& p) { p.max_spheres = 0; }, "max_spheres"},
      {[](OptimizedFillingParameters& p) { p.max_spheres = -3; }, "max_spheres"},
      {[](OptimizedFillingParameters& p) { p.r_min = 0.0; }, "r_min"},
      {[](OptimizedFillingParameters& p) { p.r_min = -0.1; }, "r_min"},
      {[](OptimizedFillingParameters& p) { p.protrusion = -0.01; }, "protrusion"},
      {[](OptimizedFillingParameters& p) { p.target_volume_deviation = -0.05; },
       "target_volume_deviation"},
      {[](OptimizedFillingParameters& p) { p.target_moment_deviation = 1.0; },
       "target_moment_deviation"},
      {[](OptimizedFillingParameters& p) { p.voxels_per_radius = 0; }, "voxels_per_radius"},
      {[](OptimizedFillingParameters& p) { p.iterations = -1; }, "iterations"},
  };
  for (const Case& c : cases) {
    OptimizedFillingParameters p;
    c.set(p);
    auto r = FillOptimized(mesh, 1e-3, p);
    ASSERT_FALSE(r.ok()) << c.field;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(c.field), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find("allowed range"), std::string::npos)
        << r.status().message();
  }
  EXPECT_FALSE(FillOptimized(mesh, 0.0, OptimizedFillingParameters{}).ok());
  EXPECT_FALSE(FillOptimized(mesh, -1e-3, OptimizedFillingParameters{}).ok());
  // An open surface bounds no volume.
  TriangleMesh open = mesh;
  open.triangles.pop_back();
  auto r = FillOptimized(open, 1e-3, OptimizedFillingParameters{});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("does not bound a volume"), std::string::npos)
      << r.status().message();
}

TEST(OptimizedFilling, NonStarShapedSurfaceIsAnError) {
  // r(u) = c00 Y00 + c10 Y10 with |c10| large enough that r < 0 towards −z.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(sh::CoefficientCount(2));
  c[0] = 1e-3 * std::sqrt(4.0 * std::numbers::pi);
  c[2] = 3e-3;
  auto surface = ShSurface::Create(2, c);
  ASSERT_TRUE(surface.ok());
  auto t = BuildShapeTemplate(surface.value(), "lobe", "analytic");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("not star-shaped"), std::string::npos)
      << t.status().message();
  EXPECT_NE(t.status().message().find("lobe"), std::string::npos) << t.status().message();
}

TEST(ClumpFidelity, ConcentricSmallerSphereHasClosedFormFigures) {
  // Grain: sphere of radius R; clump: one sphere of radius 0.9 R at its centre.
  // IoU = 0.9³, both surface distances 0.1 R = 0.1 r_eq.
  const double radius = 1e-3;
  const ShSurface grain = testing::SphereSurface(radius);
  const ClumpFidelity f = MeasureClumpFidelity(grain, Vec3::Zero(), Mat3::Identity(),
                                               {{Vec3::Zero(), 0.9 * radius}}, radius);
  EXPECT_NEAR(f.iou, 0.729, 3 * f.iou_standard_error + 0.003);
  // Within the sampling resolution (grain points about 0.035 R apart).
  EXPECT_NEAR(f.grain_to_clump, 0.1, 0.005);
  EXPECT_NEAR(f.clump_to_grain, 0.1, 0.005);
  EXPECT_DOUBLE_EQ(f.smallest_radius, 0.9);
  // A member shifted by 0.2 R along x: it reaches 0.1 R beyond the grain on one side and stays
  // 0.3 R inside it on the other, so both largest distances are 0.3 R.
  const ClumpFidelity g = MeasureClumpFidelity(grain, Vec3::Zero(), Mat3::Identity(),
                                               {{Vec3(0.2 * radius, 0, 0), 0.9 * radius}}, radius);
  EXPECT_NEAR(g.grain_to_clump, 0.3, 0.01);
  EXPECT_NEAR(g.clump_to_grain, 0.3, 0.01);
  EXPECT_LT(g.iou, f.iou);
}

TEST(TemplateLibrary, OptimizedTemplatesRoundTripAndVersionOneFilesStillRead) {
  auto surface = ReadNistShFile(testing::NistFile("00003"));
  ASSERT_TRUE(surface.ok());
  ShapeTemplateOptions o;
  o.optimized = Quick();
  o.optimized.max_spheres = 8;
  o.clump_sampling.points_per_replica = 1024;
  o.paper_monte_carlo.points_per_replica = 256;
  auto t = BuildShapeTemplate(surface.value(), "grain", "file", o);
  ASSERT_TRUE(t.ok()) << t.status().message();
  const std::string path = ::testing::TempDir() + "/optimized-library.h5";
  ASSERT_TRUE(WriteTemplateLibrary(path, {t.value()}).ok());
  auto read = ReadTemplateLibrary(path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  const ShapeTemplate& b = read->front();
  EXPECT_EQ(b.method, FillingMethod::kOptimized);
  EXPECT_EQ(b.optimized.max_spheres, 8);
  EXPECT_EQ(b.optimized.voxels_per_radius, 12);
  EXPECT_EQ(b.optimized.protrusion, t->optimized.protrusion);
  EXPECT_TRUE(b.fidelity.measured);
  EXPECT_EQ(b.fidelity.iou, t->fidelity.iou);
  EXPECT_EQ(b.fidelity.grain_to_clump, t->fidelity.grain_to_clump);
  EXPECT_EQ(b.fidelity.clump_to_grain, t->fidelity.clump_to_grain);
  EXPECT_EQ(b.fidelity.smallest_radius, t->fidelity.smallest_radius);
  EXPECT_EQ(b.spheres.size(), t->spheres.size());
  std::filesystem::remove(path);

  // A library written by the format-1 code (Ferellec–McDowell, 6 spheres, level 2), kept as it was.
  auto old =
      ReadTemplateLibrary(std::string(GRAINDEM_SOURCE_DIR) + "/tests/shape/data/library-v1.h5");
  ASSERT_TRUE(old.ok()) << old.status().message();
  ASSERT_EQ(old->size(), 1u);
  const ShapeTemplate& v1 = old->front();
  EXPECT_EQ(v1.method, FillingMethod::kPaper);
  EXPECT_EQ(v1.spheres.size(), 6u);
  EXPECT_EQ(v1.filling.max_spheres, 6);
  EXPECT_EQ(v1.mesh_level, 2);
  EXPECT_FALSE(v1.fidelity.measured);
  const double r_eq = std::cbrt(3.0 * v1.particle.volume / (4.0 * std::numbers::pi));
  double smallest = v1.spheres.front().radius;
  for (const Sphere& s : v1.spheres) smallest = std::min(smallest, s.radius);
  EXPECT_DOUBLE_EQ(v1.fidelity.smallest_radius, smallest / r_eq);
  EXPECT_GE(v1.fidelity.smallest_radius, 0.1);  // its r_min
}

}  // namespace
}  // namespace graindem
