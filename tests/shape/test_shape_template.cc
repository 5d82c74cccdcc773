// A template built from a real particle: body frame at the centre of mass along the principal
// axes, sensible descriptors, and an exact round trip through the library file.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/io/template_library.h"
#include "engine/shape/clump.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/shape_template.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

ShapeTemplateOptions SmallOptions() {
  ShapeTemplateOptions o;
  o.mesh_level = 3;
  o.method = FillingMethod::kPaper;
  o.filling.p_max = 0.3;
  o.clump_sampling.points_per_replica = 4096;
  o.paper_monte_carlo.points_per_replica = 1250;
  return o;
}

TEST(ShapeTemplate, ClumpLivesInThePrincipalBodyFrame) {
  const auto surface = ReadNistShFile(testing::NistFile("00010"));
  ASSERT_TRUE(surface.ok());
  const auto t = BuildShapeTemplate(surface.value(), "p10", "file", SmallOptions());
  ASSERT_TRUE(t.ok()) << t.status().message();
  const double r_eq = std::cbrt(3 * t->particle.volume / (4 * std::numbers::pi));
  // The clump approximates the particle, whose centre of mass is the body origin and whose
  // principal axes are the body axes: its own centroid and products of inertia are small.
  EXPECT_LT(t->clump.estimate.centroid.norm(), 0.1 * r_eq);
  const Mat3& i = t->clump.estimate.inertia;
  EXPECT_LT(std::abs(i(0, 1)) + std::abs(i(0, 2)) + std::abs(i(1, 2)), 0.15 * i.trace() / 3);
  // Body frame → source frame maps each member centre inside the SH particle.
  for (const Sphere& s : t->spheres) {
    EXPECT_TRUE(t->surface.Contains(t->body_origin + t->body_axes * s.center));
  }
  EXPECT_LT(t->accuracy.volume_deviation, 0.0) << "inscribed spheres under-fill";
  EXPECT_GT(t->accuracy.volume_deviation, -0.6);
  const ShapeDescriptors& d = t->descriptors;
  EXPECT_NEAR(d.equivalent_diameter, 2 * r_eq, 1e-12 * r_eq);
  EXPECT_GT(d.sphericity, 0.6);
  EXPECT_LT(d.sphericity, 1.0);
  EXPECT_GE(d.length, d.width);
  EXPECT_GE(d.width, d.thickness);
  EXPECT_GT(d.convexity, 0.8);
  EXPECT_LE(d.convexity, 1.0 + 1e-12);
}

TEST(ShapeTemplate, SphereDescriptorsAreOne) {
  const auto t = BuildShapeTemplate(testing::SphereSurface(1e-3), "ball", "analytic", SmallOptions());
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_EQ(t->spheres.size(), 1u);
  EXPECT_NEAR(t->descriptors.sphericity, 1.0, 1e-10);
  EXPECT_NEAR(t->descriptors.elongation, 1.0, 1e-2);
  EXPECT_NEAR(t->descriptors.flatness, 1.0, 1e-2);
  EXPECT_NEAR(t->descriptors.convexity, 1.0, 1e-10);
  EXPECT_NEAR(t->accuracy.volume_deviation, 0.0, 5 * t->accuracy.volume_deviation_error + 1e-3);
}

TEST(TemplateLibrary, WriteReadRoundTripsEveryField) {
  std::vector<ShapeTemplate> written;
  for (const char* id : {"00019", "00023"}) {
    const auto surface = ReadNistShFile(testing::NistFile(id));
    ASSERT_TRUE(surface.ok());
    auto t = BuildShapeTemplate(surface.value(), std::string("MA106A-1-fine-") + id, testing::NistFile(id), SmallOptions());
    ASSERT_TRUE(t.ok());
    written.push_back(std::move(t.value()));
  }
  const std::string path = ::testing::TempDir() + "/library.h5";
  ASSERT_TRUE(WriteTemplateLibrary(path, written).ok());
  const auto read = ReadTemplateLibrary(path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  ASSERT_EQ(read->size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const ShapeTemplate& a = written[k];
    const ShapeTemplate& b = read.value()[k];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.source, b.source);
    EXPECT_EQ(a.surface.coefficients(), b.surface.coefficients());
    ASSERT_EQ(a.spheres.size(), b.spheres.size());
    for (size_t i = 0; i < a.spheres.size(); ++i) {
      EXPECT_EQ(a.spheres[i].center, b.spheres[i].center);
      EXPECT_EQ(a.spheres[i].radius, b.spheres[i].radius);
    }
    EXPECT_EQ(a.particle.volume, b.particle.volume);
    EXPECT_EQ(a.particle.inertia, b.particle.inertia);
    EXPECT_EQ(a.particle_frame.axes, b.particle_frame.axes);
    EXPECT_EQ(a.clump.estimate.volume, b.clump.estimate.volume);
    EXPECT_EQ(a.clump.principal.moments, b.clump.principal.moments);
    EXPECT_EQ(a.clump_monte_carlo.points, b.clump_monte_carlo.points);
    EXPECT_EQ(a.accuracy.volume_deviation, b.accuracy.volume_deviation);
    EXPECT_EQ(a.accuracy_monte_carlo.moment_deviation, b.accuracy_monte_carlo.moment_deviation);
    EXPECT_EQ(a.descriptors.convexity, b.descriptors.convexity);
    EXPECT_EQ(a.filling.p_max, b.filling.p_max);
    EXPECT_EQ(a.filling.order, b.filling.order);
  }
}

TEST(TemplateLibrary, BadFilesAndNamesAreErrors) {
  const std::string path = ::testing::TempDir() + "/not-a-library.h5";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("plain text", f);
    std::fclose(f);
  }
  EXPECT_FALSE(ReadTemplateLibrary(path).ok());
  EXPECT_FALSE(ReadTemplateLibrary(::testing::TempDir() + "/missing.h5").ok());
  ShapeTemplate t;
  t.name = "a/b";
  EXPECT_FALSE(WriteTemplateLibrary(path, {t}).ok());
  t.name = "same";
  EXPECT_FALSE(WriteTemplateLibrary(path, {t, t}).ok());
}

}  // namespace
}  // namespace graindem
