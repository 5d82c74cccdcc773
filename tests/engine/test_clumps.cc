// Rigid multisphere clumps against theory: torque-free tops (energy, angular momentum, the
// Dzhanibekov flip, symmetric-top precession), momentum in clump collisions, free fall, a
// dumbbell coming to rest lying flat, a one-member clump behaving as a plain sphere, and a pile
// whose idle members are skipped moving bit for bit as one where every member is visited.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/physics/rigid_rotation.h"
#include "tests/engine/test_util.h"

namespace graindem {
namespace {

using testing::FloorPlane;
using testing::PaperMaterial;

struct ClumpInit {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 omega = Vec3::Zero();
  Quat orientation = Quat::Identity();
  double mass = 1e-5;
  Vec3 inertia = Vec3::Constant(1e-12);
  std::vector<Vec3> offsets{Vec3::Zero()};
  std::vector<double> radii{0.5e-3};
};

World MakeClumpWorld(const std::vector<ClumpInit>& clumps, const std::vector<Wall>& walls,
                     const WorldSettings& settings, const Material& material = PaperMaterial()) {
  Bodies bodies;
  MemberSpheres members;
  for (const ClumpInit& c : clumps) {
    AddClumpBody(bodies, members, c.position, c.velocity, c.omega, c.orientation, c.mass,
                 c.mass / 2600.0, c.inertia, c.offsets, c.radii, 0);
  }
  return World(MaterialTable({material}), std::move(bodies), std::move(members), walls, settings);
}

Vec3 BodyOmega(const World& w, Index b) {
  return w.bodies().orientation[b].conjugate() * w.bodies().angular_velocity[b];
}

Vec3 AngularMomentum(const World& w, Index b) {
  return WorldAngularMomentum(w.bodies().orientation[b], w.bodies().inertia[b],
                              w.bodies().angular_velocity[b]);
}

TEST(TorqueFreeTop, AsymmetricTopConservesEnergyAndMomentumAndFlips) {
  ClumpInit c;
  c.inertia = Vec3(1.0, 2.0, 3.0) * 1e-12;
  c.omega = Vec3(1e-3, 10.0, 1e-3);  // near the intermediate axis (body y)
  WorldSettings ws;
  ws.time_step = 1e-4;
  World world = MakeClumpWorld({c}, {}, ws);
  ASSERT_TRUE(world.has_clumps());
  const double e0 = world.RotationalKineticEnergy();
  const Vec3 l0 = AngularMomentum(world, 0);
  int flips = 0;
  double last_sign = 1.0, worst_e = 0.0, worst_l = 0.0;
  for (int i = 0; i < 100000; ++i) {
    ASSERT_TRUE(world.Step().ok());
    worst_e = std::max(worst_e, std::abs(world.RotationalKineticEnergy() / e0 - 1.0));
    worst_l = std::max(worst_l, std::abs(AngularMomentum(world, 0).norm() / l0.norm() - 1.0));
    const double sign = BodyOmega(world, 0).y() > 0 ? 1.0 : -1.0;
    if (sign != last_sign) ++flips;
    last_sign = sign;
  }
  std::printf("relative drift: energy %.2e, |L| %.2e; %d flips in 10 s\n", worst_e, worst_l, flips);
  EXPECT_LT(worst_e, 1e-6);
  EXPECT_LT(worst_l, 1e-6);
  EXPECT_LT((AngularMomentum(world, 0) - l0).norm(), 1e-9 * l0.norm());
  // Dzhanibekov: rotation about the intermediate axis is unstable and flips repeatedly
  // (growth rate ω √((I2−I1)(I3−I2)/(I1 I3)) = 5.8 /s: a flip every ~2.5 s from ε = 1e-4).
  EXPECT_GE(flips, 2);
}

TEST(TorqueFreeTop, SymmetricTopPrecessesAtTheAnalyticRate) {
  // I1 = I2 = I, I3: in the body frame ω⊥ turns about axis 3 at Ω = (I3 − I) ω3 / I.
  ClumpInit c;
  const double i1 = 2e-12, i3 = 3e-12, w3 = 20.0;
  c.inertia = Vec3(i1, i1, i3);
  c.omega = Vec3(2.0, 0.0, w3);
  WorldSettings ws;
  ws.time_step = 2e-5;
  World world = MakeClumpWorld({c}, {}, ws);
  const int steps = 200000;  // 4 s: Ω = 10 rad/s, ~6 turns
  double angle = 0.0, previous = std::atan2(BodyOmega(world, 0).y(), BodyOmega(world, 0).x());
  for (int i = 0; i < steps; ++i) {
    ASSERT_TRUE(world.Step().ok());
    const Vec3 wb = BodyOmega(world, 0);
    const double a = std::atan2(wb.y(), wb.x());
    double d = a - previous;
    if (d > std::numbers::pi) d -= 2 * std::numbers::pi;
    if (d < -std::numbers::pi) d += 2 * std::numbers::pi;
    angle += d;
    previous = a;
  }
  const double expected = (i3 - i1) / i1 * w3;
  const double measured = angle / (steps * ws.time_step);  // Euler: ω̇1 = −Ω ω2, ω̇2 = Ω ω1
  std::printf("precession %.6f rad/s, analytic %.6f rad/s\n", measured, expected);
  EXPECT_NEAR(measured / expected, 1.0, 1e-3);
}

TEST(ClumpFreeFall, IsExactForAnyOrientation) {
  ClumpInit c;
  c.offsets = {Vec3(0.6e-3, 0, 0), Vec3(-0.6e-3, 0, 0), Vec3(0, 0.3e-3, 0.2e-3)};
  c.radii = {0.5e-3, 0.4e-3, 0.3e-3};
  c.inertia = Vec3(1.1e-12, 2.3e-12, 2.9e-12);
  c.orientation = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  c.velocity = Vec3(0.1, -0.2, 0.3);
  c.omega = Vec3(5, -3, 8);
  WorldSettings ws;
  ws.time_step = 1e-5;
  ws.gravity = Vec3(0, 0, -9.81);
  World world = MakeClumpWorld({c}, {}, ws);
  const double e_rot = world.RotationalKineticEnergy();
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) ASSERT_TRUE(world.Step().ok());
  const double t = steps * ws.time_step;
  const Vec3 expected = c.position + c.velocity * t + 0.5 * ws.gravity * t * t;
  // Velocity Verlet is exact for a constant force: what remains is round-off of N additions.
  const Vec3 v_exact = c.velocity + ws.gravity * t;
  const double round_off = 4.0 * steps * std::numeric_limits<double>::epsilon();
  EXPECT_LT((world.bodies().position[0] - expected).norm(), round_off * expected.norm());
  EXPECT_LT((world.bodies().velocity[0] - v_exact).norm(), round_off * v_exact.norm());
  EXPECT_NEAR(world.RotationalKineticEnergy() / e_rot, 1.0, 1e-6);
}

TEST(ClumpCollision, ConservesLinearAndAngularMomentum) {
  ClumpInit a, b;
  a.offsets = {Vec3(0.5e-3, 0, 0), Vec3(-0.5e-3, 0, 0)};
  a.radii = {0.5e-3, 0.5e-3};
  a.mass = 2.0e-6;
  a.inertia = Vec3(1.0e-13, 3.0e-13, 3.2e-13);
  a.position = Vec3(-1.1e-3, 0.2e-3, 0.0);
  a.velocity = Vec3(0.3, 0.0, 0.02);
  a.omega = Vec3(10, 40, -20);
  b = a;
  b.orientation = Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ()));
  b.position = Vec3(1.1e-3, -0.1e-3, 0.1e-3);
  b.velocity = Vec3(-0.3, 0.05, 0.0);
  b.omega = Vec3(-30, 0, 15);
  WorldSettings ws;
  ws.time_step = 2e-8;
  World world = MakeClumpWorld({a, b}, {}, ws, PaperMaterial(0.5, 0.4));
  auto momenta = [&](Vec3& p, Vec3& l, double& scale) {
    p.setZero();
    l.setZero();
    scale = 0.0;
    for (Index k = 0; k < 2; ++k) {
      const Vec3 pk = world.bodies().mass[k] * world.bodies().velocity[k];
      const Vec3 orbital = world.bodies().position[k].cross(pk);
      const Vec3 spin = AngularMomentum(world, k);
      p += pk;
      l += orbital + spin;
      scale += orbital.norm() + spin.norm();
    }
  };
  Vec3 p0, l0, p1, l1;
  double s0 = 0, s1 = 0;
  momenta(p0, l0, s0);
  size_t contact_steps = 0;
  for (int i = 0; i < 100000; ++i) {
    ASSERT_TRUE(world.Step().ok());
    contact_steps += !world.Contacts().empty();
  }
  ASSERT_GT(contact_steps, 100u);
  momenta(p1, l1, s1);
  EXPECT_LT((p1 - p0).norm(), 1e-12 * (world.bodies().mass[0] * 0.6));
  EXPECT_LT((l1 - l0).norm(), 1e-11 * s0);
  EXPECT_GT((world.bodies().velocity[0] - a.velocity).norm(), 0.05);  // they did collide
}

TEST(Dumbbell, DroppedOnAPlaneComesToRestLyingFlat) {
  const double r = 0.5e-3, rho = 2600.0, half = 0.7e-3;
  const double ms = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  ClumpInit c;
  c.offsets = {Vec3(half, 0, 0), Vec3(-half, 0, 0)};
  c.radii = {r, r};
  c.mass = 2 * ms;
  const double axial = 2 * 0.4 * ms * r * r;
  c.inertia = Vec3(axial, axial + 2 * ms * half * half, axial + 2 * ms * half * half);
  c.orientation = Quat(Eigen::AngleAxisd(0.6, Vec3::UnitY()));  // tilted 34°
  c.position = Vec3(0, 0, 2.5e-3);
  WorldSettings ws;
  ws.time_step = 1e-6;
  ws.gravity = Vec3(0, 0, -9.81);
  World world = MakeClumpWorld({c}, {FloorPlane()}, ws);
  for (int i = 0; i < 300000; ++i) ASSERT_TRUE(world.Step().ok());
  const Vec3 axis = world.bodies().orientation[0] * Vec3::UnitX();
  EXPECT_LT(std::abs(axis.z()), std::sin(0.5 * std::numbers::pi / 180.0)) << axis.transpose();
  EXPECT_LT(world.bodies().velocity[0].norm(), 1e-4);
  EXPECT_NEAR(world.bodies().position[0].z(), r, 0.02 * r);
  // Both members carry the weight.
  int touching = 0;
  for (const ContactRecord& k : world.Contacts()) touching += k.j < 0;
  EXPECT_EQ(touching, 2);
}

TEST(OneMemberClump, MovesExactlyAsAPlainSphere) {
  const double r = 1e-3, rho = 2600.0;
  const double mass = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  WorldSettings ws;
  ws.time_step = 1e-7;
  ws.gravity = Vec3(0, 0, -9.81);
  std::vector<Wall> walls = {FloorPlane()};
  const Vec3 x0(0, 0, 1.2e-3), v0(0.3, 0.1, -0.4), w0(5, -20, 3);
  World sphere = testing::MakeWorld({PaperMaterial()}, {{x0, v0, w0, r, rho}}, walls, ws);
  ClumpInit c;
  c.position = x0;
  c.velocity = v0;
  c.omega = w0;
  c.mass = mass;
  c.inertia = Vec3::Constant(0.4 * mass * r * r);
  c.radii = {r};
  World clump = MakeClumpWorld({c}, walls, ws);
  EXPECT_EQ(clump.kernel_name(), sphere.kernel_name());
  for (int i = 0; i < 20000; ++i) {
    ASSERT_TRUE(sphere.Step().ok());
    ASSERT_TRUE(clump.Step().ok());
  }
  EXPECT_EQ(clump.bodies().position[0], sphere.bodies().position[0]);
  EXPECT_EQ(clump.bodies().velocity[0], sphere.bodies().velocity[0]);
  EXPECT_EQ(clump.bodies().angular_velocity[0], sphere.bodies().angular_velocity[0]);
  EXPECT_NE(sphere.bodies().angular_velocity[0], w0);  // the wall contact did act
}

// The force pass visits only members with a listed pair or wall (ClumpMembers::SetActive): the
// trajectory must be bitwise that of visiting every member.
TEST(IdleMembers, SkippingThemChangesNoBit) {
  std::vector<ClumpInit> clumps;
  for (int k = 0; k < 27; ++k) {
    ClumpInit c;
    c.offsets = {Vec3::Zero(), Vec3(0.5e-3, 0, 0), Vec3(-0.25e-3, 0.43e-3, 0),
                 Vec3(-0.25e-3, -0.43e-3, 0), Vec3(0, 0, 0.5e-3)};
    c.radii = {0.45e-3, 0.3e-3, 0.35e-3, 0.3e-3, 0.25e-3};
    c.mass = 3e-6;
    c.inertia = Vec3(2.0e-13, 2.5e-13, 3.0e-13);
    c.position = Vec3(1.75e-3 * (k % 3) + 1.3e-3, 1.75e-3 * (k / 3 % 3) + 1.3e-3,
                      1.75e-3 * (k / 9) + 0.9e-3);
    c.orientation = Quat(Eigen::AngleAxisd(0.7 * k, Vec3(1.0, 0.3 * k, -0.5).normalized()));
    c.velocity = Vec3(0.4 * std::sin(k), 0.4 * std::cos(1.3 * k), -0.8);
    c.omega = Vec3(50.0 * std::sin(2.0 * k), -30.0, 20.0 * std::cos(k));
    clumps.push_back(c);
  }
  auto plane = [](Vec3 p, Vec3 n) {
    Wall w = FloorPlane();
    w.point = p;
    w.normal = n;
    return w;
  };
  const double box = 6.1e-3;
  const std::vector<Wall> walls = {FloorPlane(), plane(Vec3::Zero(), Vec3::UnitX()),
                                   plane(Vec3(box, 0, 0), -Vec3::UnitX()),
                                   plane(Vec3::Zero(), Vec3::UnitY()),
                                   plane(Vec3(0, box, 0), -Vec3::UnitY())};
  WorldSettings ws;
  ws.time_step = 2e-7;
  ws.gravity = Vec3(0, 0, -9.81);
  WorldSettings every = ws;
  every.skip_idle_members = false;
  World skipping = MakeClumpWorld(clumps, walls, ws);
  World reference = MakeClumpWorld(clumps, walls, every);
  const Index members = skipping.members().size();
  Index fewest_active = members, most_contacts = 0;
  for (int i = 0; i < 10000; ++i) {
    ASSERT_TRUE(skipping.Step().ok());
    ASSERT_TRUE(reference.Step().ok());
    fewest_active = std::min(fewest_active, skipping.clump_members().active_count());
    if (i % 200 != 0) continue;
    most_contacts = std::max(most_contacts, static_cast<Index>(skipping.Contacts().size()));
    for (Index b = 0; b < skipping.bodies().size(); ++b) {
      ASSERT_EQ(skipping.bodies().position[b], reference.bodies().position[b]) << b << " " << i;
      ASSERT_EQ(skipping.bodies().velocity[b], reference.bodies().velocity[b]) << b << " " << i;
      ASSERT_EQ(skipping.bodies().angular_velocity[b], reference.bodies().angular_velocity[b]);
      ASSERT_EQ(skipping.bodies().orientation[b].coeffs(),
                reference.bodies().orientation[b].coeffs());
    }
    for (size_t w = 0; w < walls.size(); ++w) {
      ASSERT_EQ(skipping.wall_forces()[w], reference.wall_forces()[w]) << w << " " << i;
    }
    // Readers of member positions get every member's, the skipped ones included.
    const Vec3* xs = skipping.sphere_positions();
    const Vec3* xr = reference.sphere_positions();
    for (Index m = 0; m < members; ++m) ASSERT_EQ(xs[m], xr[m]) << m << " " << i;
  }
  EXPECT_GE(most_contacts, 10);  // a pile with clump–clump and wall contacts
  EXPECT_LT(fewest_active, members);  // and some members were skipped
  EXPECT_EQ(reference.clump_members().active_count(), 0);  // the reference skipped none
}

}  // namespace
}  // namespace graindem
