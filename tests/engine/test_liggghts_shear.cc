// The direct shear box and the consolidation in LIGGGHTS 3.8 (tests/support/liggghts_shear.h)
// against graindem on the same grains: the servo platen holds σn, a frictional specimen carries
// a shear stress near graindem's with the two halves in balance, a frictionless one carries
// little (so the friction reset reaches LIGGGHTS), and LIGGGHTS consolidates the same loose
// sample to the target at a void ratio near graindem's. Skipped where `liggghts` is not
// installed (deploy/install-deps.sh installs it). 150 spheres in a 10 mm box, 50 mm/s to 10 %.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/scenes/direct_shear.h"
#include "engine/scenes/specimen.h"
#include "tests/scenes/specimen_test_options.h"
#include "tests/support/liggghts_driver.h"
#include "tests/support/liggghts_shear.h"

namespace graindem {
namespace {

constexpr double kStress = 50e3;

SpecimenOptions Options() { return testing::SmallSpecimen(150, 10e-3, 30e-3, kStress); }

const Specimen& SharedSpecimen() {
  static const Specimen specimen = [] {
    auto s = MakeSpecimen(Options());
    EXPECT_TRUE(s.ok()) << s.status().message();
    return s.value();
  }();
  return specimen;
}

DirectShearOptions Shear(double friction) {
  DirectShearOptions d;
  d.friction = friction;
  d.shear_velocity_m_s = 0.05;
  d.rayleigh_fraction = 0.2;
  d.max_shear_ratio = 0.1;
  d.residual_from_ratio = 0.07;
  d.sample_interval_ratio = 0.002;
  d.snapshot_ratios = {};
  d.peak_snapshot = false;
  d.keep_force_chains = false;
  return d;
}

std::string WorkDir(const std::string& name) { return ::testing::TempDir() + "/liggghts_" + name; }

StatusOr<liggghts::ShearBoxRun> LiggghtsShear(const Specimen& sp, const ShearResult& ours,
                                              double friction, const std::string& name) {
  liggghts::ShearBoxOptions o;
  o.work_dir = WorkDir(name);
  o.shear = Shear(friction);
  o.time_step = ours.time_step_s;
  return liggghts::RunDirectShear(sp, o);
}

#define SKIP_WITHOUT_LIGGGHTS()                                                       \
  if (!liggghts::Available()) {                                                       \
    GTEST_SKIP() << "liggghts is not installed (deploy/install-deps.sh installs it)"; \
  }

TEST(LiggghtsShearBox, HoldsTheNormalStressAndCarriesGraindemsShearStress) {
  SKIP_WITHOUT_LIGGGHTS();
  const Specimen& sp = SharedSpecimen();
  auto ours = RunDirectShear(sp, Shear(0.4));
  ASSERT_TRUE(ours.ok()) << ours.status().message();
  auto run = LiggghtsShear(sp, ours.value(), 0.4, "shear_frictional");
  ASSERT_TRUE(run.ok()) << run.status().message();
  const ShearResult& r = run->result;
  EXPECT_EQ(run->lost_atoms, 0);
  ASSERT_GE(r.series.size(), 40u);
  // The servo platen (kp from graindem's gain) holds σn as graindem's does: measured mean
  // 1.9 % above the target, RMS deviation of the interval averages 1.9 % (graindem 2.0 %).
  EXPECT_NEAR(r.normal_stress_mean_pa / kStress, 1.0, 0.03);
  EXPECT_LT(r.normal_stress_rms_deviation, 0.06);
  // A dense μ = 0.4 specimen: measured τ_peak/σn = 0.727 (graindem 0.730); the two halves
  // carry the same force (quasi-static balance; measured ratio 0.9998).
  EXPECT_GT(r.peak_shear_stress_pa, 0.5 * kStress);
  EXPECT_LT(r.peak_shear_stress_pa, 1.2 * kStress);
  EXPECT_NEAR(r.peak_shear_stress_pa / ours->peak_shear_stress_pa, 1.0, 0.15);
  double moving = 0.0, fixed = 0.0;
  for (size_t k = 1; k < r.series.size(); ++k) {
    moving += r.series[k].shear_stress_moving_nominal_pa;
    fixed += r.series[k].shear_stress_fixed_nominal_pa;
  }
  EXPECT_NEAR(fixed / moving, 1.0, 0.05);
  // It dilates, as dense packings do (measured 4.5 % in both).
  EXPECT_GT(r.max_dilation, 0.01);
}

TEST(LiggghtsShearBox, FrictionlessSpecimenCarriesLittleShearStress) {
  SKIP_WITHOUT_LIGGGHTS();
  const Specimen& sp = SharedSpecimen();
  auto ours = RunDirectShear(sp, Shear(0.0));
  ASSERT_TRUE(ours.ok()) << ours.status().message();
  auto run = LiggghtsShear(sp, ours.value(), 0.0, "shear_frictionless");
  ASSERT_TRUE(run.ok()) << run.status().message();
  // As graindem's bound (tests/scenes/test_direct_shear.cc): frictionless spheres resist shear
  // only geometrically (measured τ_peak/σn = 0.349, graindem 0.346).
  EXPECT_LT(run->result.peak_shear_stress_pa / kStress, 0.45);
  EXPECT_LT(ours->peak_shear_stress_pa / kStress, 0.45);
}

TEST(LiggghtsConsolidation, ReachesTheTargetNearGraindemsVoidRatio) {
  SKIP_WITHOUT_LIGGGHTS();
  const Specimen& ours = SharedSpecimen();
  auto sample = InsertLooseSample(Options());
  ASSERT_TRUE(sample.ok()) << sample.status().message();
  liggghts::ConsolidationRunOptions o;
  o.work_dir = WorkDir("consolidation");
  o.specimen = Options();
  o.time_step = ours.run.time_step_s;
  auto run = liggghts::ConsolidateSample(sample.value(), o);
  ASSERT_TRUE(run.ok()) << run.status().message();
  const SpecimenState& s = run->specimen.state;
  EXPECT_TRUE(s.equilibrium);
  EXPECT_NEAR(s.top_stress_pa / kStress, 1.0, 0.01);
  EXPECT_NEAR(s.bottom_stress_pa / kStress, 1.0, 0.05);
  // Same grains, walls, speeds and law: the void ratios differ by the chaotic history of the
  // fall and approach (measured e = 0.676 against graindem's 0.688).
  EXPECT_NEAR(s.void_ratio, ours.state.void_ratio, 0.03);
}

}  // namespace
}  // namespace graindem
