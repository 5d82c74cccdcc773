// The direct shear box: particles stay in the box, a frictionless sample carries little shear
// stress, a μ = 0.4 sample shows a peak and dilation, the servo holds σn, the micro outputs
// exist at the requested ratios, the result files are written; a two-stress campaign gives a
// Mohr–Coulomb line.
//
// Speed knobs (docs/direct-shear.md): 400 spheres in a 10 mm box, shear at 50 mm/s (inertial
// number ≈ 1.4e-3), time step 0.2 t_R. The frictional test is the largest in the suite
// (≈ 1 s in Release).
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/io/h5.h"
#include "engine/io/shear_result.h"
#include "engine/scenes/campaign.h"
#include "engine/scenes/direct_shear.h"
#include "tests/scenes/specimen_test_options.h"

namespace graindem {
namespace {

using testing::SmallSpecimen;

DirectShearOptions FastShear(double friction) {
  DirectShearOptions d;
  d.friction = friction;
  d.wall_friction = friction;
  d.shear_velocity_m_s = 0.05;
  d.rayleigh_fraction = 0.2;
  d.sample_interval_ratio = 0.005;
  return d;
}

const Specimen& SharedSpecimen() {
  static const Specimen specimen = [] {
    auto s = MakeSpecimen(SmallSpecimen(400, 10e-3, 30e-3, 50e3));
    EXPECT_TRUE(s.ok()) << s.status().message();
    return s.value();
  }();
  return specimen;
}

TEST(DirectShear, FrictionlessSampleCarriesLittleShearStressAndKeepsItsParticles) {
  const Specimen& sp = SharedSpecimen();
  auto r = RunDirectShear(sp, FastShear(0.0));
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->escaped_bodies, 0);
  EXPECT_EQ(r->bodies, sp.bodies.size());
  // Frictionless spheres still resist shear geometrically, but weakly: the critical-state
  // friction of μ = 0 sphere packings is μ* ≈ 0.1 (Peyneau & Roux 2008). In this 6.7 d wide box
  // grains jammed against the edges of the halves' side walls add to it: measured mean
  // τ/σn = 0.22 and peak 0.36, against a peak of ≈ 2 for μ = 0.4 (next test). Mean over the test:
  double mean = 0.0;
  for (const ShearSample& s : r->series) mean += s.shear_stress_pa;
  mean /= static_cast<double>(r->series.size());
  EXPECT_LT(mean / r->normal_stress_target_pa, 0.3);
  EXPECT_LT(r->peak_shear_stress_pa / r->normal_stress_target_pa, 0.45);
  // No contact can mobilise friction it does not have.
  EXPECT_EQ(r->snapshots.back().mobilisation.count, 0);
  // Frictionless side walls take vertical force only at their edges and the wing (grains of
  // the lower half pushed up against them): measured 10% of the top load.
  double top = 0.0, plane = 0.0;
  for (size_t k = 1; k < r->series.size(); ++k) {
    top += r->series[k].normal_stress_pa;
    plane += r->series[k].upper_box_vertical_stress_pa;
  }
  EXPECT_LT(plane / top, 1.2);
}

TEST(DirectShear, FrictionalSampleShowsAPeakAndDilation) {
  const Specimen& sp = SharedSpecimen();
  DirectShearOptions d = FastShear(0.4);
  auto r = RunDirectShear(sp, d);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->escaped_bodies, 0);
  const double sn = r->normal_stress_target_pa;
  // Dense sample: a clear peak above the residual (softening), reached before the end.
  EXPECT_GT(r->peak_shear_stress_pa / sn, 0.5);
  EXPECT_GT(r->peak_shear_stress_pa, 1.1 * r->residual_shear_stress_pa);
  EXPECT_LT(r->peak_shear_ratio, 0.16);
  // Shear-induced dilation: the top wall rises, void ratio grows.
  EXPECT_GT(r->max_dilation, 0.01);
  EXPECT_GT(r->series.back().void_ratio, r->series.front().void_ratio);
  EXPECT_GT(r->series.back().volume_change_m3, 0.0);
  // The servo holds σn (interval averages); its deviation is reported.
  EXPECT_LT(r->normal_stress_rms_deviation, 0.05);
  // Side walls with μ = 0.4 hold the dilating upper half down: while it rises (shear ratio 2%
  // to the peak) they carry a large share of the top load on top of it (measured 79%, against
  // 10% from edges and wing alone in the frictionless test above).
  double top = 0.0, plane = 0.0;
  for (const ShearSample& p : r->series) {
    if (p.shear_ratio < 0.02 || p.shear_ratio > r->peak_shear_ratio) continue;
    top += p.normal_stress_pa;
    plane += p.upper_box_vertical_stress_pa;
  }
  EXPECT_GT(plane / top, 1.4);
  // Quasi-static enough for a test of the machinery.
  EXPECT_LT(r->series.back().inertial_number, 3e-3);
  // Corrected area gives the larger stress once the halves are offset.
  const ShearSample& last = r->series.back();
  EXPECT_NEAR(last.shear_stress_moving_corrected_pa,
              last.shear_stress_moving_nominal_pa / (1.0 - last.shear_ratio),
              1e-9 * std::abs(last.shear_stress_moving_nominal_pa));
  // Micro outputs at 0, 5, 10, 15, 20% and at the peak.
  ASSERT_EQ(r->snapshots.size(), 6u);
  EXPECT_EQ(r->snapshots.back().label, "peak");
  EXPECT_NEAR(r->snapshots.back().shear_ratio, r->peak_shear_ratio, 1e-9);
  const MicroSnapshot& before = r->snapshots.front();
  const MicroSnapshot& peak = r->snapshots.back();
  EXPECT_NEAR(static_cast<double>(before.strong_contacts) / static_cast<double>(before.contacts), 0.2, 0.02);
  // Before shearing the strong chains are near-vertical; shearing tilts them towards the shear
  // direction and raises the anisotropy and the friction mobilisation.
  EXPECT_GT(before.strong_fabric.principal_angle_shear_plane_deg, 55.0);
  EXPECT_LT(before.strong_fabric.principal_angle_shear_plane_deg, 125.0);
  EXPECT_LT(peak.strong_fabric.principal_angle_shear_plane_deg, 80.0);
  EXPECT_GT(peak.strong_fabric.anisotropy, before.strong_fabric.anisotropy);
  EXPECT_GT(peak.mobilisation.mean, 0.3);
  EXPECT_LT(before.mobilisation.mean, 0.1);
  double sum = 0.0;
  for (double p : peak.mobilisation.probability) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(peak.force_chains.size(), static_cast<size_t>(peak.contacts));

  const std::string path =
      (std::filesystem::temp_directory_path() / "graindem_test_shear.h5").string();
  ASSERT_TRUE(WriteShearResultFile(path, r.value()).ok());
  H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(h5::ReadStringAttribute(file.openGroup("/"), "format"), kShearResultFormat);
  EXPECT_EQ(h5::ReadDoubles(file, "/series/shear_stress_pa").size(), r->series.size());
  EXPECT_EQ(h5::ReadDoubles(file, "/snapshots/peak/strong_rose_fraction").size(), 18u);
  EXPECT_DOUBLE_EQ(h5::ReadDoubleAttribute(file.openGroup("/"), "peak_shear_stress_pa"),
                   r->peak_shear_stress_pa);
  file.close();
  std::filesystem::remove(path);
}

TEST(DirectShear, BadOptionsNameTheField) {
  DirectShearOptions d;
  d.max_shear_ratio = 1.5;
  EXPECT_NE(ValidateDirectShearOptions(d).message().find("direct_shear.max_shear_ratio"),
            std::string::npos);
  d = DirectShearOptions{};
  d.snapshot_ratios = {0.3};
  EXPECT_NE(ValidateDirectShearOptions(d).message().find("snapshot_ratios"), std::string::npos);
  d = DirectShearOptions{};
  d.shear_velocity_m_s = 0.0;
  EXPECT_EQ(ValidateDirectShearOptions(d).code(), StatusCode::kInvalidArgument);
}

TEST(Campaign, TwoStressesGiveAMohrCoulombLine) {
  CampaignOptions c;
  c.specimen = SmallSpecimen(200, 8e-3, 25e-3, 50e3);
  c.shear = FastShear(0.4);
  c.shear.max_shear_ratio = 0.1;
  c.shear.residual_from_ratio = 0.08;
  c.shear.snapshot_ratios = {0.0};
  c.shear.keep_force_chains = false;
  c.normal_stresses_pa = {30e3, 60e3};
  auto r = RunCampaign(c);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->tests.size(), 2u);
  // Same loose sample, denser under the higher stress; stronger under the higher stress.
  EXPECT_LT(r->tests[1].specimen.void_ratio, r->tests[0].specimen.void_ratio);
  EXPECT_GT(r->tests[1].shear.peak_shear_stress_pa, r->tests[0].shear.peak_shear_stress_pa);
  // Two points: the line passes through both.
  EXPECT_NEAR(r->peak_fit.r_squared, 1.0, 1e-12);
  EXPECT_GT(r->peak_fit.friction_angle_deg, 15.0);
  EXPECT_LT(r->peak_fit.friction_angle_deg, 75.0);
  const std::string path =
      (std::filesystem::temp_directory_path() / "graindem_test_campaign.h5").string();
  ASSERT_TRUE(WriteCampaignFile(path, r.value()).ok());
  H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(h5::ReadDoubles(file, "/table/peak_shear_stress_pa").size(), 2u);
  file.close();
  std::filesystem::remove(path);
  EXPECT_FALSE(RunCampaign(CampaignOptions{c.specimen, c.shear, {50e3}, {}, {}}).ok());
}

}  // namespace
}  // namespace graindem
