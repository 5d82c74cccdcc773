// Binary collisions against theory: Hertz contact duration and energy recovery (e = 1),
// coefficient of restitution (sphere–sphere and sphere–wall), conservation of linear and angular
// momentum in oblique impacts with friction and spin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/physics/time_step.h"
#include "tests/engine/test_util.h"

namespace graindem {
namespace {

using testing::FloorPlane;
using testing::MakeWorld;
using testing::PaperMaterial;
using testing::SphereInit;

struct ImpactResult {
  double contact_time = 0.0;  // [s]
  Vec3 relative_velocity_before, relative_velocity_after;
};

// Two spheres approaching along x; runs until they separate.
ImpactResult HeadOnImpact(double restitution, double speed, double dt) {
  const double r = 1e-3;
  std::vector<SphereInit> s(2);
  s[0].position = Vec3(-r - 1e-6, 0, 0);
  s[0].velocity = Vec3(0.5 * speed, 0, 0);
  s[1].position = Vec3(r + 1e-6, 0, 0);
  s[1].velocity = Vec3(-0.5 * speed, 0, 0);
  WorldSettings ws;
  ws.time_step = dt;
  World world = MakeWorld({PaperMaterial(restitution, 0.0)}, s, {}, ws);
  ImpactResult out;
  out.relative_velocity_before = s[0].velocity - s[1].velocity;
  int contact_steps = 0;
  bool touched = false;
  for (int step = 0; step < 10'000'000; ++step) {
    EXPECT_TRUE(world.Step().ok());
    const double gap = (world.bodies().position[1] - world.bodies().position[0]).norm() - 2 * r;
    if (gap < 0) {
      ++contact_steps;
      touched = true;
    } else if (touched) {
      break;
    }
  }
  out.contact_time = contact_steps * dt;
  out.relative_velocity_after = world.bodies().velocity[0] - world.bodies().velocity[1];
  return out;
}

TEST(HertzImpact, ElasticContactDurationMatchesHertzTheory) {
  const double speed = 0.2;  // relative approach speed [m/s]
  const Material m = PaperMaterial(1.0, 0.0);
  const double radius = 1e-3, density = 2600.0;
  const double mass = density * 4.0 / 3.0 * M_PI * radius * radius * radius;
  const double y_eff = CombineMaterials(m, m).y_eff;
  const double expected = HertzContactTime(0.5 * mass, 0.5 * radius, y_eff, speed);
  const ImpactResult r = HeadOnImpact(1.0, speed, expected / 2000.0);
  std::printf("contact time %.6g s, Hertz %.6g s (ratio %.5f)\n", r.contact_time, expected,
              r.contact_time / expected);
  EXPECT_NEAR(r.contact_time / expected, 1.0, 0.01);
  // Elastic: kinetic energy (∝ v²) restored within 1e-4.
  const double ratio = r.relative_velocity_after.squaredNorm() / r.relative_velocity_before.squaredNorm();
  EXPECT_NEAR(ratio, 1.0, 1e-4);
}

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, SphereSphereMatchesInput) {
  const double e = GetParam();
  const ImpactResult r = HeadOnImpact(e, 0.5, 2e-8);
  const double measured = -r.relative_velocity_after.x() / r.relative_velocity_before.x();
  std::printf("sphere-sphere: input e = %.3f, measured %.5f\n", e, measured);
  EXPECT_NEAR(measured / e, 1.0, 0.01) << "measured e = " << measured;
}

TEST_P(Restitution, SphereWallMatchesInput) {
  const double e = GetParam();
  const double r = 1e-3;
  WorldSettings ws;
  ws.time_step = 2e-8;
  World world = MakeWorld({PaperMaterial(e, 0.0)}, {{Vec3(0, 0, r + 1e-6), Vec3(0, 0, -0.5)}},
                          {FloorPlane()}, ws);
  bool touched = false;
  for (int step = 0; step < 10'000'000; ++step) {
    ASSERT_TRUE(world.Step().ok());
    const bool contact = world.bodies().position[0].z() < r;
    if (contact) touched = true;
    if (touched && !contact) break;
  }
  const double measured = world.bodies().velocity[0].z() / 0.5;
  std::printf("sphere-wall: input e = %.3f, measured %.5f\n", e, measured);
  EXPECT_NEAR(measured / e, 1.0, 0.01) << "measured e = " << measured;
}

INSTANTIATE_TEST_SUITE_P(PaperRange, Restitution, ::testing::Values(0.3, 0.5, 0.9));

struct Momenta {
  Vec3 linear = Vec3::Zero();   // Σ m v
  Vec3 angular = Vec3::Zero();  // Σ (x × m v + I ω) about the origin
  double angular_scale = 0.0;   // Σ of the magnitudes of the terms (round-off scale)
  double linear_scale = 0.0;
};

Momenta MomentaOf(const World& w) {
  Momenta m;
  const Bodies& b = w.bodies();
  for (Index i = 0; i < b.size(); ++i) {
    const Vec3 p = b.mass[i] * b.velocity[i];
    const Vec3 orbital = b.position[i].cross(p);
    const Vec3 spin = b.inertia[i].cwiseProduct(b.angular_velocity[i]);
    m.linear += p;
    m.angular += orbital + spin;
    m.linear_scale += p.norm();
    m.angular_scale += orbital.norm() + spin.norm();
  }
  return m;
}

TEST(Momentum, ObliqueFrictionalImpactWithSpinConservesLinearAndAngularMomentum) {
  std::vector<SphereInit> s(2);
  s[0] = {Vec3(-1.2e-3, 0.3e-3, 0.1e-3), Vec3(0.4, 0.05, 0.0), Vec3(30, -50, 80), 1.0e-3, 2600.0};
  s[1] = {Vec3(0.9e-3, -0.2e-3, 0.0), Vec3(-0.3, 0.0, 0.02), Vec3(-40, 10, 0), 0.8e-3, 2000.0};
  WorldSettings ws;
  ws.time_step = 5e-8;
  World world = MakeWorld({PaperMaterial(0.5, 0.4)}, s, {}, ws);
  world.UpdateNeighbors();
  world.ComputeForces();
  const Momenta m0 = MomentaOf(world);
  bool touched = false;
  for (int step = 0; step < 200000; ++step) {
    ASSERT_TRUE(world.Step().ok());
    if (!world.Contacts().empty()) touched = true;
  }
  ASSERT_TRUE(touched);
  const Momenta m1 = MomentaOf(world);
  // Round-off only: 2e5 steps of ~1e-16 relative error each, on the scale of the terms.
  EXPECT_LT((m1.linear - m0.linear).norm(), 1e-11 * m0.linear_scale);
  EXPECT_LT((m1.angular - m0.angular).norm(), 1e-11 * m0.angular_scale);
  // The collision did change the individual momenta (the test is not vacuous).
  EXPECT_GT((world.bodies().velocity[0] - s[0].velocity).norm(), 0.05);
}

}  // namespace
}  // namespace graindem
