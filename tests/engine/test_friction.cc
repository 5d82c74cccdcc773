// Friction and rolling against theory.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/engine/test_util.h"

namespace graindem {
namespace {

using testing::FloorPlane;
using testing::MakeWorld;
using testing::PaperMaterial;

// Resting overlap of a sphere of weight mg on a wall: mg = 4/3 Y* √R δ^(3/2).
double RestingOverlap(double radius, double density, const Material& m, double g) {
  const double mass = density * 4.0 / 3.0 * M_PI * std::pow(radius, 3);
  const double y_eff = CombineMaterials(m, m).y_eff;
  return std::pow(3.0 * mass * g / (4.0 * y_eff * std::sqrt(radius)), 2.0 / 3.0);
}

// A sphere launched sliding without spin on a frictional plane ends rolling at 5/7 of its
// initial speed (angular impulse about the contact point is conserved).
TEST(Friction, SlidingSphereEndsRollingAtFiveSevenths) {
  const double r = 1e-3, rho = 2600.0, g = 9.81, v0 = 0.5, mu = 0.4;
  const Material m = PaperMaterial(0.3, mu);
  WorldSettings ws;
  ws.gravity = Vec3(0, 0, -g);
  ws.time_step = 1e-6;
  World world = MakeWorld({m}, {{Vec3(0, 0, r - RestingOverlap(r, rho, m, g)), Vec3(v0, 0, 0)}},
                          {FloorPlane()}, ws);
  // Slip ends at t = 2 v0 / (7 μ g) ≈ 0.036 s; run well past it.
  const double t_slip = 2.0 * v0 / (7.0 * mu * g);
  const int steps = static_cast<int>(2.5 * t_slip / ws.time_step);
  for (int i = 0; i < steps; ++i) ASSERT_TRUE(world.Step().ok());
  const Vec3 v = world.bodies().velocity[0];
  const Vec3 w = world.bodies().angular_velocity[0];
  EXPECT_NEAR(v.x() / v0, 5.0 / 7.0, 0.005 * 5.0 / 7.0);
  // Rolling without slip: the contact point is at rest, v = ω r.
  EXPECT_NEAR(w.y() * r / v.x(), 1.0, 0.005);
}

// With μ = 0 a sliding sphere keeps its speed and never spins.
TEST(Friction, FrictionlessSphereSlidesForever) {
  const double r = 1e-3, rho = 2600.0, g = 9.81;
  const Material m = PaperMaterial(0.3, 0.0);
  WorldSettings ws;
  ws.gravity = Vec3(0, 0, -g);
  ws.time_step = 1e-6;
  World world = MakeWorld({m}, {{Vec3(0, 0, r - RestingOverlap(r, rho, m, g)), Vec3(0.5, 0, 0)}},
                          {FloorPlane()}, ws);
  for (int i = 0; i < 100000; ++i) ASSERT_TRUE(world.Step().ok());
  EXPECT_DOUBLE_EQ(world.bodies().velocity[0].x(), 0.5);
  EXPECT_EQ(world.bodies().angular_velocity[0].norm(), 0.0);
}

// CDT rolling resistance: a sphere rolling on a plane decelerates at a = (5/7) μr g (torque
// μr Fn R on a rolling sphere: (I + m R²) ω̇ = −μr m g R).
TEST(RollingResistance, RollingSphereDeceleratesAtTheCdtRate) {
  const double r = 1e-3, rho = 2600.0, g = 9.81, v0 = 0.2, mu_r = 0.05;
  Material m = PaperMaterial(0.3, 0.4);
  m.rolling_friction = mu_r;
  WorldSettings ws;
  ws.gravity = Vec3(0, 0, -g);
  ws.time_step = 1e-6;
  ws.rolling_resistance = true;
  World world = MakeWorld({m},
                          {{Vec3(0, 0, r - RestingOverlap(r, rho, m, g)), Vec3(v0, 0, 0),
                            Vec3(0, v0 / r, 0)}},
                          {FloorPlane()}, ws);
  EXPECT_NE(world.kernel_name().find("rolling"), std::string::npos);
  const double t = 0.1;
  const int steps = static_cast<int>(t / ws.time_step);
  for (int i = 0; i < steps; ++i) ASSERT_TRUE(world.Step().ok());
  const double expected = v0 - 5.0 / 7.0 * mu_r * g * t;
  // The arm is cri = R − δ/2 and the torque uses the elastic part of Fn: 1% agreement.
  EXPECT_NEAR(world.bodies().velocity[0].x(), expected, 0.01 * (v0 - expected));
}

}  // namespace
}  // namespace graindem
