// The direct shear box: particles stay in the box, a frictionless sample carries little shear
// stress, a μ = 0.4 sample shows a peak and dilation, the servo holds σn, the micro outputs
// exist at the requested ratios, the result files are written; a two-stress campaign gives a
// Mohr–Coulomb line.
//
// Speed knobs (docs/direct-shear.md): 400 spheres in a 10 mm box, shear at 50 mm/s (inertial
// number ≈ 1.4e-3), time step 0.2 t_R. The frictional test is the largest in the suite
// (≈ 1 s in Release).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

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
  // The peak snapshot is taken at the sample of the highest τ (the raw peak: the run cannot know
  // the smoothed peak until its window has passed), here within one window of the smoothed one.
  EXPECT_DOUBLE_EQ(r->snapshots.back().shear_stress_pa, r->peak_shear_stress_raw_pa);
  EXPECT_NEAR(r->snapshots.back().shear_ratio, r->peak_shear_ratio, d.peak_window_ratio + 1e-9);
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

// Velocity from an inertial-number ceiling: v = I H / d √(σn/ρ), with H the height between the
// specimen's walls and d the number mean of its bodies' volume-equivalent diameters, measured
// here from the specimen itself; the test runs at that velocity and records it.
TEST(DirectShear, VelocityFromAnInertialNumberFollowsTheDefinition) {
  const Specimen& sp = SharedSpecimen();
  const double height = sp.walls[kSpecimenTop].point.z() - sp.walls[kSpecimenBottom].point.z();
  double sum_d = 0.0;
  for (double v : sp.body_volume_m3) sum_d += std::cbrt(6.0 * v / std::numbers::pi);
  const double d = sum_d / static_cast<double>(sp.body_volume_m3.size());
  // 1–2 mm uniform by number: mean 1.5 mm, within the sampling error of 400 draws.
  EXPECT_NEAR(d, 1.5e-3, 0.05e-3);
  const double sn = 40e3, rho = sp.density_kg_m3, target = 1e-3;
  const double expected = target * height / d * std::sqrt(sn / rho);

  DirectShearOptions o = FastShear(0.4);
  o.normal_stress_pa = sn;
  o.max_inertial_number = target;
  o.shear_velocity_m_s = 123.0;  // ignored when the velocity comes from I
  auto rate = ResolveShearRate(sp, o);
  ASSERT_TRUE(rate.ok()) << rate.status().message();
  EXPECT_TRUE(rate->from_inertial_number);
  EXPECT_NEAR(rate->height_m, height, 1e-15);
  EXPECT_NEAR(rate->mean_diameter_m, d, 1e-15);
  EXPECT_NEAR(rate->velocity_m_s, expected, 1e-12 * expected);
  EXPECT_NEAR(rate->inertial_number, target, 1e-12 * target);
  // σn = 0 → the specimen's consolidation stress, v ∝ √σn.
  o.normal_stress_pa = 0.0;
  auto at_consolidation = ResolveShearRate(sp, o);
  ASSERT_TRUE(at_consolidation.ok());
  EXPECT_NEAR(at_consolidation->velocity_m_s / expected, std::sqrt(sp.target_stress_pa / sn),
              1e-12);
  // Without a ceiling the given velocity is used and its I reported.
  o.max_inertial_number = 0.0;
  o.shear_velocity_m_s = 0.02;
  auto given = ResolveShearRate(sp, o);
  ASSERT_TRUE(given.ok());
  EXPECT_FALSE(given->from_inertial_number);
  EXPECT_DOUBLE_EQ(given->velocity_m_s, 0.02);
  EXPECT_NEAR(given->inertial_number,
              0.02 / height * d / std::sqrt(sp.target_stress_pa / rho), 1e-15);

  // A short test at that velocity: the walls move at it (displacement = v t), the result and
  // its file record it, and the series' I starts at the target (H grows as the sample dilates).
  o = FastShear(0.4);
  o.normal_stress_pa = sn;
  o.max_inertial_number = target;
  o.max_shear_ratio = 0.01;
  o.residual_from_ratio = 0.005;
  o.peak_window_ratio = 0.0;
  o.snapshot_ratios = {0.0};
  o.keep_force_chains = false;
  o.accuracy = "fast";
  auto r = RunDirectShear(sp, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_NEAR(r->options.shear_velocity_m_s, expected, 1e-12 * expected);
  EXPECT_NEAR(r->rate.inertial_number, target, 1e-12 * target);
  const ShearSample& last = r->series.back();
  EXPECT_NEAR(last.displacement_m, expected * last.time_s, 1e-6 * last.displacement_m);
  for (size_t k = 1; k < r->series.size(); ++k) {
    // I = (v/H) d / √(σn/ρ) with this sample's H and σn.
    const ShearSample& p = r->series[k];
    const double h = p.top_wall_z_m - sp.walls[kSpecimenBottom].point.z();
    EXPECT_NEAR(p.inertial_number, expected / h * d / std::sqrt(p.normal_stress_pa / rho),
                1e-9 * p.inertial_number);
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / "graindem_test_shear_rate.h5").string();
  ASSERT_TRUE(WriteShearResultFile(path, r.value()).ok());
  {
    H5::H5File file(path, H5F_ACC_RDONLY);
    const H5::Group root = file.openGroup("/");
    EXPECT_NEAR(h5::ReadDoubleAttribute(root, "shear_velocity_m_s"), expected, 1e-12 * expected);
    EXPECT_NEAR(h5::ReadDoubleAttribute(root, "start_inertial_number"), target, 1e-12 * target);
    EXPECT_DOUBLE_EQ(h5::ReadDoubleAttribute(root, "max_inertial_number"), target);
    EXPECT_NEAR(h5::ReadDoubleAttribute(root, "start_height_m"), height, 1e-15);
    EXPECT_NEAR(h5::ReadDoubleAttribute(root, "mean_diameter_m"), d, 1e-15);
    EXPECT_EQ(h5::ReadStringAttribute(root, "shear_velocity_source"), "max_inertial_number");
    EXPECT_EQ(h5::ReadStringAttribute(root, "accuracy"), "fast");
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path.substr(0, path.size() - 3) + ".xdmf");
}

TEST(DirectShear, InertialNumberCeilingOutsideItsRangeIsRefused) {
  for (double bad : {-1e-4, 0.011, std::numeric_limits<double>::quiet_NaN()}) {
    DirectShearOptions d;
    d.max_inertial_number = bad;
    const Status s = ValidateDirectShearOptions(d);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(s.message().find("direct_shear.max_inertial_number"), std::string::npos);
    EXPECT_NE(s.message().find("[0, 0.01]"), std::string::npos) << s.message();
  }
  DirectShearOptions ok;
  ok.max_inertial_number = kMaxShearInertialNumber;
  EXPECT_TRUE(ValidateDirectShearOptions(ok).ok());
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
  CampaignOptions one = c;
  one.normal_stresses_pa = {50e3};
  EXPECT_FALSE(RunCampaign(one).ok());
  CampaignOptions none = c;
  none.concurrent_tests = 0;
  EXPECT_NE(RunCampaign(none).status().message().find("campaign.concurrent_tests"),
            std::string::npos);

  // Both tests at once, one engine thread each: the same results bit for bit as one after
  // another (each test is deterministic and does not depend on the other).
  CampaignOptions both = c;
  both.concurrent_tests = 2;
  auto r2 = RunCampaign(both);
  ASSERT_TRUE(r2.ok()) << r2.status().message();
  ASSERT_EQ(r2->tests.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(r2->tests[k].normal_stress_pa, r->tests[k].normal_stress_pa);
    EXPECT_EQ(r2->tests[k].specimen.void_ratio, r->tests[k].specimen.void_ratio);
    EXPECT_EQ(r2->tests[k].shear.peak_shear_stress_pa, r->tests[k].shear.peak_shear_stress_pa);
    EXPECT_EQ(r2->tests[k].shear.residual_shear_stress_pa,
              r->tests[k].shear.residual_shear_stress_pa);
    EXPECT_EQ(r2->tests[k].shear.series.size(), r->tests[k].shear.series.size());
  }
  EXPECT_EQ(r2->peak_fit.friction_angle_deg, r->peak_fit.friction_angle_deg);

  // The walls closed once: the 60 kPa specimen went on from the 30 kPa one's approach, and is
  // the specimen consolidated from its start, bit for bit.
  EXPECT_EQ(r->tests[0].specimen_run.approach_steps_shared, 0);
  EXPECT_GT(r->tests[1].specimen_run.approach_steps_shared, 0);
  EXPECT_EQ(r2->tests[1].specimen_run.approach_steps_shared,
            r->tests[1].specimen_run.approach_steps_shared);
  auto sample = InsertLooseSample(c.specimen);
  ASSERT_TRUE(sample.ok());
  auto alone = ConsolidateSpecimen(sample.value(), CampaignSpecimenOptions(c, 1));
  ASSERT_TRUE(alone.ok());
  EXPECT_EQ(alone->state.void_ratio, r->tests[1].specimen.void_ratio);
  EXPECT_EQ(alone->run.steps, r->tests[1].specimen_run.steps);
}

}  // namespace
}  // namespace graindem
