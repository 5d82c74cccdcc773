// Stage early stop and continuation after a step, the per-pair friction override of MaterialTable, and the peak pick of a
// shear series (moving average) against hand values.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "engine/physics/material.h"
#include "engine/scenes/direct_shear.h"
#include "engine/scenes/stage.h"
#include "tests/engine/test_util.h"

namespace graindem {
namespace {

class StopAt final : public StepElement {
 public:
  explicit StopAt(std::int64_t at) : at_(at) {}
  const char* name() const override { return "stop_at"; }
  Status Run(World&, std::int64_t step) override {
    if (step == at_) StopStage("goal reached at step " + std::to_string(step));
    return Status::Ok();
  }

 private:
  std::int64_t at_;
};

class Counter final : public StepElement {
 public:
  const char* name() const override { return "counter"; }
  Status Run(World&, std::int64_t) override {
    ++runs;
    return Status::Ok();
  }
  Status Teardown(World&) override {
    torn_down = true;
    return Status::Ok();
  }
  int runs = 0;
  bool torn_down = false;
};

World EmptyWorld() {
  WorldSettings settings;
  settings.time_step = 1e-6;
  return testing::MakeWorld({testing::PaperMaterial()}, {}, {}, settings);
}

// A stage continued after its step 40 (from a checkpoint) runs steps 41…100 with their own
// numbers: a periodic element fires on the steps it fires on in an uninterrupted run.
TEST(Stage, AStageContinuedAfterAStepRunsTheRestWithTheSameStepNumbers) {
  World world = EmptyWorld();
  std::vector<std::int64_t> fired;
  Stage stage("test", 100);
  stage.Add(MakePeriodic("every_25", 25, [&fired](World&, std::int64_t step) {
    fired.push_back(step);
    return Status::Ok();
  }));
  auto counter = std::make_unique<Counter>();
  Counter* c = counter.get();
  stage.Add(std::move(counter));
  stage.set_first_step(40);
  ASSERT_TRUE(stage.Run(world).ok());
  EXPECT_EQ(c->runs, 60);
  EXPECT_EQ(stage.steps_run(), 100);
  EXPECT_EQ(fired, (std::vector<std::int64_t>{50, 75, 100}));
}

TEST(Stage, AnElementStopsItsStageAfterTheCurrentStepWithoutAnError) {
  World world = EmptyWorld();
  Stage stage("test", 100);
  stage.Add(std::make_unique<StopAt>(7));
  auto counter = std::make_unique<Counter>();
  Counter* c = counter.get();
  stage.Add(std::move(counter));
  const Status s = stage.Run(world);
  EXPECT_TRUE(s.ok()) << s.message();
  // The stopping step completes: the element after the stopper runs for step 7, then no more.
  EXPECT_EQ(c->runs, 7);
  EXPECT_TRUE(c->torn_down);
  EXPECT_EQ(stage.steps_run(), 7);
  EXPECT_TRUE(stage.stopped_early());
  EXPECT_EQ(stage.stopped_by(), "stop_at");
  EXPECT_EQ(stage.stop_reason(), "goal reached at step 7");
  // Run again: the stop request is cleared by Setup.
  EXPECT_TRUE(stage.Run(world).ok());
  EXPECT_EQ(c->runs, 14);
}

TEST(Stage, RunsAllStepsWhenNobodyStopsAndErrorsStillEndIt) {
  World world = EmptyWorld();
  Stage full("full", 12);
  auto counter = std::make_unique<Counter>();
  Counter* c = counter.get();
  full.Add(std::move(counter));
  ASSERT_TRUE(full.Run(world).ok());
  EXPECT_EQ(c->runs, 12);
  EXPECT_FALSE(full.stopped_early());
  EXPECT_EQ(full.steps_run(), 12);

  Stage failing("failing", 12);
  failing.Add(MakePeriodic("fail", 5, [](World&, std::int64_t step) {
    return Internal("failed at step " + std::to_string(step));
  }));
  const Status s = failing.Run(world);
  EXPECT_EQ(s.code(), StatusCode::kInternal);
  EXPECT_EQ(s.message(), "failed at step 5");
  EXPECT_FALSE(failing.stopped_early());
}

TEST(Stage, PeriodicElementsCountTheStagesStepsOrTheWorlds) {
  World world = EmptyWorld();
  Stage first("first", 3);
  AddDynamicsElements(first);
  ASSERT_TRUE(first.Run(world).ok());
  ASSERT_EQ(world.step_count(), 3);
  // A second stage of 12 steps takes the World from step 3 to 15: every 5th of its own steps
  // is 5 and 10; every 5th World step is 5, 10 and 15 (what a resumed job must keep).
  std::vector<std::int64_t> stage_steps, world_steps;
  Stage second("second", 12);
  AddDynamicsElements(second);
  second.Add(MakePeriodic("stage", 5, [&](World&, std::int64_t step) {
    stage_steps.push_back(step);
    return Status::Ok();
  }));
  second.Add(MakePeriodic(
      "world", 5,
      [&](World&, std::int64_t step) {
        world_steps.push_back(step);
        return Status::Ok();
      },
      StepCount::kWorld));
  ASSERT_TRUE(second.Run(world).ok());
  EXPECT_EQ(stage_steps, (std::vector<std::int64_t>{5, 10}));
  EXPECT_EQ(world_steps, (std::vector<std::int64_t>{5, 10, 15}));
}

TEST(MaterialTable, PairFrictionOverrideLeavesEverythingElseAsTheMeanRule) {
  const Material a{"a", 5e7, 0.15, 0.3, 0.4, 0.1};
  const Material b{"b", 7e7, 0.25, 0.5, 0.6, 0.0};
  MaterialTable t({a, b});
  const PairCoefficients ab = CombineMaterials(a, b);
  EXPECT_DOUBLE_EQ(t.pair(0, 1).friction, 0.5);
  ASSERT_TRUE(t.SetPairFriction(0, 1, 0.0).ok());
  EXPECT_EQ(t.pair(0, 1).friction, 0.0);
  EXPECT_EQ(t.pair(1, 0).friction, 0.0);
  EXPECT_EQ(t.pair(0, 1).rolling_friction, ab.rolling_friction);  // not given: unchanged
  EXPECT_EQ(t.pair(0, 1).y_eff, ab.y_eff);
  EXPECT_EQ(t.pair(0, 1).beta, ab.beta);
  EXPECT_EQ(t.pair(0, 0).friction, 0.4);
  EXPECT_EQ(t.pair(1, 1).friction, 0.6);
  ASSERT_TRUE(t.SetPairFriction(1, 1, 0.2, 0.05).ok());
  EXPECT_EQ(t.pair(1, 1).rolling_friction, 0.05);

  const Status bad_index = t.SetPairFriction(0, 2, 0.1);
  EXPECT_EQ(bad_index.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad_index.message().find("[0, 2)"), std::string::npos) << bad_index.message();
  const Status bad_mu = t.SetPairFriction(0, 1, -0.1);
  EXPECT_EQ(bad_mu.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad_mu.message().find("friction = -0.1"), std::string::npos) << bad_mu.message();
  EXPECT_EQ(t.pair(0, 1).friction, 0.0);  // unchanged by the refused calls
}

// A sphere sliding on a floor decelerates at μ g while it slips (until v = 5/7 v0): the
// override, not the mean of the two materials (0.4), sets μ; μ = 0 keeps v0.
TEST(MaterialTable, PairFrictionOverrideSetsTheSlidingDecelerationOnAWall) {
  const double r = 1e-3, rho = 2600.0, g = 9.81, v0 = 0.1;
  const Material m = testing::PaperMaterial(0.3, 0.4);
  const PairCoefficients pc = CombineMaterials(m, m);
  const double mass = rho * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
  // Hertz equilibrium overlap under the weight: m g = 4/3 Y* √R δ^1.5.
  const double delta = std::pow(mass * g / (4.0 / 3.0 * pc.y_eff * std::sqrt(r)), 2.0 / 3.0);
  for (double mu : {0.0, 0.25}) {
    WorldSettings settings;
    settings.gravity = Vec3(0, 0, -g);
    settings.time_step = 2e-7;
    testing::SphereInit s;
    s.position = Vec3(0, 0, r - delta);
    s.velocity = Vec3(v0, 0, 0);
    s.radius = r;
    s.density = rho;
    Bodies bodies;
    MemberSpheres members;
    AddSphereBody(bodies, members, s.position, s.velocity, s.omega, r, rho, 0);
    MaterialTable table({m, m});
    ASSERT_TRUE(table.SetPairFriction(0, 1, mu).ok());
    World world(std::move(table), std::move(bodies), std::move(members),
                {testing::FloorPlane(0.0, 1)}, settings);
    const double t_end = 5e-3;  // slipping lasts 2 v0 / (7 μ g) = 11.6 ms at μ = 0.25
    while (world.time() < t_end) {
      ASSERT_TRUE(world.Step().ok());
    }
    const double dv = v0 - world.bodies().velocity[0].x();
    EXPECT_NEAR(dv, mu * g * world.time(), 0.03 * 0.25 * g * t_end + 1e-9) << "mu " << mu;
  }
}

std::vector<ShearSample> Series(const std::vector<double>& tau) {
  std::vector<ShearSample> s(tau.size());
  for (size_t k = 0; k < tau.size(); ++k) {
    s[k].shear_ratio = 0.002 * static_cast<double>(k);
    s[k].shear_stress_pa = tau[k];
  }
  return s;
}

TEST(PeakPick, MovingAverageDampsASingleSpikeByTheWindowLength) {
  // Sample 0 (before shearing) is ignored; samples 1..20 are 100 Pa with one spike of +50 Pa.
  std::vector<double> tau(21, 100.0);
  tau[0] = 1000.0;
  tau[10] = 150.0;
  const std::vector<ShearSample> s = Series(tau);
  const PeakPick raw = PickPeak(s, 0.0, 0.002);
  EXPECT_DOUBLE_EQ(raw.peak_pa, 150.0);
  EXPECT_DOUBLE_EQ(raw.peak_ratio, 0.020);
  EXPECT_DOUBLE_EQ(raw.noise_pa, 0.0);
  // Window 1% = 5 samples: the spike spreads to 100 + 50/5 over samples 8..12; the first of
  // them is the pick. Noise: (50 − 10)² at the spike and 10² at its 4 neighbours over 20.
  const PeakPick smooth = PickPeak(s, 0.01, 0.002);
  EXPECT_DOUBLE_EQ(smooth.peak_pa, 110.0);
  EXPECT_DOUBLE_EQ(smooth.peak_ratio, 0.016);
  EXPECT_DOUBLE_EQ(smooth.raw_peak_pa, 150.0);
  EXPECT_NEAR(smooth.noise_pa, std::sqrt((40.0 * 40.0 + 4.0 * 100.0) / 20.0), 1e-9);
}

TEST(PeakPick, MovingAverageKeepsALinearRiseAndFlattensATent) {
  // A tent 1..11..1 Pa (slope 1 Pa per sample): the 5-sample average is exact on the straight
  // parts and 11 − 6/5 at the apex.
  std::vector<double> tau = {0.0};
  for (int k = 1; k <= 21; ++k) tau.push_back(11.0 - std::abs(k - 11));
  const PeakPick p = PickPeak(Series(tau), 0.01, 0.002);
  EXPECT_NEAR(p.peak_pa, 11.0 - 1.2, 1e-12);
  EXPECT_DOUBLE_EQ(p.peak_ratio, 0.022);
}

}  // namespace
}  // namespace graindem
