// Identical scenes in graindem and LIGGGHTS 3.8 (`pair_style gran model hertz tangential
// history`, `fix wall/gran`, `fix nve/sphere`) must give the same trajectories: the contact
// law, wall law, integrator and set-up are meant to be the same, so the two codes agree to
// round-off (differences ~1e-12 relative) for as long as the dynamics is not chaotic.
#include <gtest/gtest.h>

#include <random>

#include "engine/scenes/scene.h"
#include "engine/scenes/sphere_bed.h"
#include "tests/support/liggghts_driver.h"

namespace graindem {
namespace {

SceneDescription ObliqueImpact() {
  SceneDescription s;
  s.materials = {Material{"sand", 5e7, 0.15, 0.3, 0.4, 0.0}};
  SphereSpec a, b;
  a.position = Vec3(0, 0, 0.0015);
  a.velocity = Vec3(0.1, 0, -0.5);
  a.angular_velocity = Vec3(0, 20, 0);
  a.radius = 1e-3;
  a.density = 2600;
  b.position = Vec3(0.0005, 0.0002, 0.0042);
  b.velocity = Vec3(-0.05, 0, -0.8);
  b.radius = 0.8e-3;
  b.density = 2600;
  s.spheres = {a, b};
  Wall floor;
  floor.normal = Vec3::UnitZ();
  s.walls = {floor};
  s.gravity = Vec3(0, 0, -9.81);
  s.duration = 0.01;
  return s;
}

// A few dozen spheres thrown into a box: many sphere–sphere and sphere–wall contacts.
SceneDescription SmallBox(bool rolling, bool limit_force) {
  SphereBedOptions o;
  o.count = 40;
  o.box_x = 6e-3;
  o.box_y = 6e-3;
  SceneDescription s = MakeSphereBed(o);
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 0.2);
  for (SphereSpec& sp : s.spheres) {
    sp.velocity = Vec3(n01(rng), n01(rng), n01(rng) - 0.3);
    sp.angular_velocity = Vec3(n01(rng), n01(rng), n01(rng)) * 100.0;
  }
  s.rolling_resistance = rolling;
  s.limit_force = limit_force;
  s.materials[0].rolling_friction = rolling ? 0.1 : 0.0;
  return s;
}

struct Deviation {
  double position = 0.0;  // max |Δx| / d_max
  double velocity = 0.0;  // max |Δv| / max |v|
  double omega = 0.0;     // max |Δω| / max |ω|
};

Deviation Compare(const SceneDescription& scene, double dt, long long steps) {
  auto world = BuildWorld([&] {
    SceneDescription s = scene;
    s.time_step = dt;
    s.neighbor_skin = 0.2e-3;
    return s;
  }());
  EXPECT_TRUE(world.ok()) << world.status().message();
  for (long long i = 0; i < steps; ++i) EXPECT_TRUE(world->Step().ok());

  liggghts::Options o;
  o.work_dir = ::testing::TempDir() + "/liggghts_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
  o.steps = steps;
  o.time_step = dt;
  o.neighbor_skin = 0.2e-3;
  auto ref = liggghts::Run(scene, o);
  EXPECT_TRUE(ref.ok()) << ref.status().message();
  Deviation d;
  if (!ref.ok()) return d;
  double v_max = 0.0, w_max = 0.0, d_max = 0.0;
  for (Index b = 0; b < world->bodies().size(); ++b) {
    v_max = std::max(v_max, ref->atoms[b].velocity.norm());
    w_max = std::max(w_max, ref->atoms[b].angular_velocity.norm());
    d_max = std::max(d_max, 2.0 * world->members().radius[b]);
  }
  for (Index b = 0; b < world->bodies().size(); ++b) {
    d.position = std::max(d.position, (world->bodies().position[b] - ref->atoms[b].position).norm() / d_max);
    d.velocity = std::max(d.velocity, (world->bodies().velocity[b] - ref->atoms[b].velocity).norm() / v_max);
    d.omega = std::max(d.omega, (world->bodies().angular_velocity[b] - ref->atoms[b].angular_velocity).norm() / w_max);
  }
  return d;
}

// Round-off agreement: positions to 1e-9 of a diameter, velocities to 1e-7 of the largest.
void ExpectRoundOffAgreement(const Deviation& d) {
  EXPECT_LT(d.position, 1e-9);
  EXPECT_LT(d.velocity, 1e-7);
  EXPECT_LT(d.omega, 1e-7);
}

class LiggghtsCrossCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!liggghts::Available()) GTEST_SKIP() << "liggghts is not installed (deploy/install-deps.sh installs it)";
  }
};

TEST_F(LiggghtsCrossCheck, ObliqueImpactsWithSpinFrictionAndWall) {
  const Deviation d = Compare(ObliqueImpact(), 1e-7, 100000);
  ExpectRoundOffAgreement(d);
}

TEST_F(LiggghtsCrossCheck, SpheresThrownIntoABox) {
  const Deviation d = Compare(SmallBox(false, false), 5e-7, 4000);
  ExpectRoundOffAgreement(d);
}

TEST_F(LiggghtsCrossCheck, RollingResistance) {
  const Deviation d = Compare(SmallBox(true, false), 5e-7, 4000);
  ExpectRoundOffAgreement(d);
}

TEST_F(LiggghtsCrossCheck, LimitForce) {
  const Deviation d = Compare(SmallBox(false, true), 5e-7, 4000);
  ExpectRoundOffAgreement(d);
}

}  // namespace
}  // namespace graindem
