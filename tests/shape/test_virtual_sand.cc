// Virtual sand: normalisation (principal frame, unit equivalent radius), and generated particles
// that are star-shaped, distinct, reproducible, and keep the shape statistics of the sources.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "engine/shape/nist_sh_file.h"
#include "engine/shape/sh_mass_properties.h"
#include "engine/shape/sh_mesh.h"
#include "engine/shape/virtual_sand.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

std::vector<ShSurface> BundledSand() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(testing::NistFolder())) {
    if (e.path().extension() == ".dat") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<ShSurface> out;
  for (const std::string& f : files) {
    auto s = ReadNistShFile(f);
    EXPECT_TRUE(s.ok()) << f;
    if (s.ok()) out.push_back(s.value());
  }
  return out;
}

TEST(VirtualSand, NormalisedShapeHasUnitEquivalentRadiusAndDiagonalInertia) {
  const std::vector<ShSurface> sand = BundledSand();
  ASSERT_GE(sand.size(), 8u);
  double r_eq = 0.0;
  auto normal = NormaliseShape(sand[0], 4, &r_eq);
  ASSERT_TRUE(normal.ok()) << normal.status().message();
  const MassProperties m = ShMassProperties(normal.value());
  EXPECT_NEAR(m.volume, 4.0 / 3.0 * std::numbers::pi, 2e-3 * m.volume);
  // In the principal frame the products of inertia vanish (to the refit accuracy).
  const double scale = m.inertia.diagonal().maxCoeff();
  EXPECT_LT(std::abs(m.inertia(0, 1)), 2e-3 * scale);
  EXPECT_LT(std::abs(m.inertia(0, 2)), 2e-3 * scale);
  EXPECT_LT(std::abs(m.inertia(1, 2)), 2e-3 * scale);
  EXPECT_GT(r_eq, 0.3e-3);  // a 1–2 mm grain
  EXPECT_LT(r_eq, 1.5e-3);
}

TEST(VirtualSand, GeneratedParticlesAreStarShapedDistinctAndKeepTheStatistics) {
  const std::vector<ShSurface> sand = BundledSand();
  VirtualSandOptions o;
  o.count = 16;
  o.seed = 7;
  auto sand_v = GenerateVirtualSand(sand, o);
  ASSERT_TRUE(sand_v.ok()) << sand_v.status().message();
  ASSERT_EQ(sand_v->particles.size(), 16u);
  EXPECT_EQ(sand_v->components.cols(), static_cast<Eigen::Index>(sand.size() - 1));
  for (size_t i = 0; i < sand_v->particles.size(); ++i) {
    EXPECT_TRUE(MeshShSurface(sand_v->particles[i], 4).ok()) << "particle " << i;
    for (size_t j = 0; j < i; ++j) {
      const auto& a = sand_v->particles[i].coefficients();
      const auto& b = sand_v->particles[j].coefficients();
      EXPECT_GT((a - b).norm(), 1e-3 * a.norm()) << i << " and " << j << " are the same";
    }
  }
  auto src = DescribeSet(sand);
  auto gen = DescribeSet(sand_v->particles);
  ASSERT_TRUE(src.ok() && gen.ok());
  std::printf("sphericity  source %.3f ± %.3f, generated %.3f ± %.3f\n", src->mean_sphericity,
              src->std_sphericity, gen->mean_sphericity, gen->std_sphericity);
  std::printf("elongation  source %.3f ± %.3f, generated %.3f ± %.3f\n", src->mean_elongation,
              src->std_elongation, gen->mean_elongation, gen->std_elongation);
  std::printf("flatness    source %.3f ± %.3f, generated %.3f ± %.3f\n", src->mean_flatness,
              src->std_flatness, gen->mean_flatness, gen->std_flatness);
  std::printf("convexity   source %.3f ± %.3f, generated %.3f ± %.3f\n", src->mean_convexity,
              src->std_convexity, gen->mean_convexity, gen->std_convexity);
  auto same_population = [](double m_src, double s_src, double m_gen, double s_gen) {
    EXPECT_LT(std::abs(m_gen - m_src), s_src) << "means " << m_src << " vs " << m_gen;
    EXPECT_GT(s_gen, 0.3 * s_src) << "spread collapsed: " << s_src << " vs " << s_gen;
    EXPECT_LT(s_gen, 3.0 * s_src) << "spread exploded: " << s_src << " vs " << s_gen;
  };
  same_population(src->mean_sphericity, src->std_sphericity, gen->mean_sphericity, gen->std_sphericity);
  same_population(src->mean_elongation, src->std_elongation, gen->mean_elongation, gen->std_elongation);
  same_population(src->mean_flatness, src->std_flatness, gen->mean_flatness, gen->std_flatness);

  // Reproducible for a seed, different for another.
  o.count = 4;
  auto again = GenerateVirtualSand(sand, o);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->particles[3].coefficients(), sand_v->particles[3].coefficients());
  o.seed = 8;
  auto other = GenerateVirtualSand(sand, o);
  ASSERT_TRUE(other.ok());
  EXPECT_NE(other->particles[3].coefficients(), sand_v->particles[3].coefficients());
}

TEST(VirtualSand, BadInputIsRefused) {
  const std::vector<ShSurface> sand = BundledSand();
  EXPECT_EQ(GenerateVirtualSand({sand[0]}, {}).status().code(), StatusCode::kInvalidArgument);
  const ShSurface low = testing::SphereSurface(1e-3, 4);
  auto mixed = GenerateVirtualSand({sand[0], low}, {});
  ASSERT_FALSE(mixed.ok());
  EXPECT_NE(mixed.status().message().find("degree"), std::string::npos);
}

}  // namespace
}  // namespace graindem
