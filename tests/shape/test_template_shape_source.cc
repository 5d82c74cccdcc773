// Specimen particles drawn from templates: exact scaling to the drawn equivalent diameter,
// uniform choice of template, and a clump specimen that inserts without overlap and
// consolidates to its target stress with the templates' solid volume.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "engine/scenes/template_shape_source.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/shape_template.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

ShapeTemplate RealTemplate(const std::string& number, int max_spheres) {
  const auto surface = ReadNistShFile(testing::NistFile(number));
  EXPECT_TRUE(surface.ok());
  ShapeTemplateOptions o;
  o.mesh_level = 3;
  o.method = FillingMethod::kPaper;
  o.filling.p_max = 0.3;
  o.filling.max_spheres = max_spheres;
  o.clump_sampling.points_per_replica = 1024;
  o.paper_monte_carlo.points_per_replica = 256;
  auto t = BuildShapeTemplate(surface.value(), "p" + number, "file", o);
  EXPECT_TRUE(t.ok()) << t.status().message();
  return t.value();
}

TEST(TemplateShapeSource, ScalesVolumeAndInertiaToTheDrawnDiameter) {
  const ShapeTemplate t = RealTemplate("00010", 8);
  auto source = TemplateShapeSource::Create({ToTemplateShape(t)}, "lib");
  ASSERT_TRUE(source.ok()) << source.status().message();
  std::mt19937_64 rng(3);
  const double d = 1.5e-3;
  const ParticleShape p = source->Make(d, rng);
  EXPECT_EQ(p.name, "p00010");
  EXPECT_NEAR(p.volume_m3, std::numbers::pi / 6 * d * d * d, 1e-12 * d * d * d);
  // Volume ∝ s³, moments ∝ s⁵, lengths ∝ s, with s = d / d_eq of the template.
  const double s = d / std::cbrt(6 * t.particle.volume / std::numbers::pi);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(p.principal_moments_per_density[k], t.particle_frame.moments[k] * std::pow(s, 5),
                1e-12 * p.principal_moments_per_density[k]);
  }
  ASSERT_EQ(p.members.size(), t.spheres.size());
  for (size_t m = 0; m < p.members.size(); ++m) {
    EXPECT_NEAR(p.members[m].radius, t.spheres[m].radius * s, 1e-15);
    EXPECT_NEAR((p.members[m].center - t.spheres[m].center * s).norm(), 0.0, 1e-15);
    EXPECT_LE(p.members[m].center.norm() + p.members[m].radius, p.bounding_radius_m * (1 + 1e-12));
  }
}

TEST(TemplateShapeSource, PicksTemplatesUniformly) {
  auto source = TemplateShapeSource::Create(
      {ToTemplateShape(RealTemplate("00010", 4)), ToTemplateShape(RealTemplate("00019", 4))}, "lib");
  ASSERT_TRUE(source.ok());
  std::mt19937_64 rng(11);
  std::map<std::string, int> count;
  for (int i = 0; i < 4000; ++i) ++count[source->Make(1e-3, rng).name];
  ASSERT_EQ(count.size(), 2u);
  // Binomial(4000, 1/2): standard deviation 31.6; ±4σ.
  for (const auto& [name, n] : count) EXPECT_NEAR(n, 2000, 127) << name;
}

TEST(TemplateShapeSource, RefusesAnEmptyLibrary) {
  auto source = TemplateShapeSource::Create({}, "empty");
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(source.status().message().find("empty"), std::string::npos);
}

TEST(TemplateShapeSource, ClumpSpecimenConsolidatesWithTemplateVolumes) {
  auto source = TemplateShapeSource::Create(
      {ToTemplateShape(RealTemplate("00010", 6)), ToTemplateShape(RealTemplate("00019", 6))}, "lib");
  ASSERT_TRUE(source.ok());
  SpecimenOptions o;
  o.count = 14;
  o.box_x_m = o.box_y_m = 5e-3;
  o.height_m = 14e-3;
  o.contact_fraction = 0.2;  // clumps: the contact rule
  o.consolidation.wall_speed_m_s = 0.2;
  o.consolidation.target_stress_pa = 10e3;
  o.consolidation.max_time_s = 0.5;
  o.shape_source = std::make_shared<TemplateShapeSource>(source.value());
  StatusOr<LooseSample> loose = InsertLooseSample(o);
  ASSERT_TRUE(loose.ok()) << loose.status().message();
  ASSERT_EQ(loose->bodies.size(), 14);
  EXPECT_GT(loose->members.size(), 14) << "clumps have several members";
  double volume = 0.0;
  for (double v : loose->body_volume_m3) volume += v;
  // Each body's volume is its drawn d_eq: between the volumes of 1 and 2 mm spheres.
  for (double v : loose->body_volume_m3) {
    EXPECT_GE(v, std::numbers::pi / 6 * 1e-9 * (1 - 1e-12));
    EXPECT_LE(v, std::numbers::pi / 6 * 8e-9 * (1 + 1e-12));
  }
  StatusOr<Specimen> sp = ConsolidateSpecimen(loose.value(), o);
  ASSERT_TRUE(sp.ok()) << sp.status().message();
  EXPECT_NEAR(sp->state.top_stress_pa, 10e3, 0.05 * 10e3);
  EXPECT_NEAR(sp->state.solid_volume_m3, volume, 1e-9 * volume);
  const double box = 5e-3 * 5e-3 * sp->state.height_m;
  EXPECT_NEAR(sp->state.void_ratio, (box - volume) / volume, 1e-9);
  EXPECT_EQ(sp->shape_source, "templates:lib");
  // Every clump keeps its members: nothing came apart or was lost.
  EXPECT_EQ(sp->members.size(), loose->members.size());
}

// Elongated clumps are inserted member against member: a box their bounding spheres could not
// fill by random sequential addition (bounding-sphere fraction far above the ≈ 0.3–0.4 it jams
// at) takes them, and no member of one clump overlaps a member of another or leaves the box.
TEST(TemplateShapeSource, ClumpsAreInsertedMemberAgainstMember) {
  auto source = TemplateShapeSource::Create(
      {ToTemplateShape(RealTemplate("00019", 12)), ToTemplateShape(RealTemplate("00023", 12))},
      "lib");
  ASSERT_TRUE(source.ok());
  SpecimenOptions o;
  o.box_x_m = o.box_y_m = 6e-3;
  o.height_m = 6e-3;
  o.count = 40;
  o.insertion_attempts = 5000;
  o.shape_source = std::make_shared<TemplateShapeSource>(source.value());
  StatusOr<LooseSample> loose = InsertLooseSample(o);
  ASSERT_TRUE(loose.ok()) << loose.status().message();
  const Bodies& b = loose->bodies;
  const MemberSpheres& m = loose->members;
  double bounding = 0.0, solid = 0.0;
  std::vector<Vec3> at(static_cast<size_t>(m.size()));
  for (Index k = 0; k < m.size(); ++k) {
    const auto i = static_cast<size_t>(k);
    const auto body = static_cast<size_t>(m.body[i]);
    at[i] = b.position[body] + b.orientation[body] * m.offset[i];
    for (int a = 0; a < 3; ++a) {
      const double box = a == 2 ? o.height_m : o.box_x_m;
      EXPECT_GE(at[i][a] - m.radius[i], -1e-15) << "member " << k;
      EXPECT_LE(at[i][a] + m.radius[i], box + 1e-15) << "member " << k;
    }
  }
  for (Index k = 0; k < b.size(); ++k) {
    const auto i = static_cast<size_t>(k);
    solid += b.volume[i];
    double r = 0.0;
    for (Index j = b.first_member[i]; j < b.first_member[i + 1]; ++j) {
      const auto u = static_cast<size_t>(j);
      r = std::max(r, (at[u] - b.position[i]).norm() + m.radius[u]);
    }
    bounding += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  const double box = o.box_x_m * o.box_y_m * o.height_m;
  EXPECT_GT(bounding / box, 0.5) << "the bounding spheres alone could not have been inserted";
  EXPECT_LT(solid / box, 0.3);
  int overlaps = 0;
  for (size_t i = 0; i < at.size(); ++i) {
    for (size_t j = i + 1; j < at.size(); ++j) {
      if (m.body[i] == m.body[j]) continue;
      const double reach = m.radius[i] + m.radius[j];
      overlaps += (at[i] - at[j]).squaredNorm() < reach * reach;
    }
  }
  EXPECT_EQ(overlaps, 0);
}

}  // namespace
}  // namespace graindem
