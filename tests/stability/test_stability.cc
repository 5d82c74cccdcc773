// Numerical-stability stress suite (docs/stability.md). Every scene is either simulated stably
// (checked against theory: restitution, Hertz static overlap, energy, force balance) or refused
// with a FAILED_PRECONDITION / INVALID_ARGUMENT message that names what went wrong; no state
// is ever non-finite without an error. Reduced sizes: the long variants (1e6 steps) are in
// bench/accuracy_time_step.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "engine/physics/time_step.h"
#include "engine/scenes/scene.h"
#include "tests/stability/stability_scenes.h"

namespace graindem {
namespace {

using namespace stability;  // NOLINT

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A run that did not complete must have stopped with a message naming the step; one that
// completed must be finite.
void ExpectStableOrClearlyRefused(const Status& status, const World& world) {
  if (status.ok()) {
    EXPECT_TRUE(AllFinite(world));
    return;
  }
  EXPECT_EQ(status.code(), StatusCode::kFailedPrecondition) << status.message();
  EXPECT_TRUE(Contains(status.message(), "at step")) << status.message();
  EXPECT_TRUE(Contains(status.message(), "bod")) << status.message();
}

// ---- time step ------------------------------------------------------------------------------

SceneDescription TwoSphereScene(double time_step) {
  SceneDescription scene;
  scene.materials = {Paper(0.5, 0.4)};
  scene.spheres.push_back({Vec3(0, 0, 0), Vec3(0, 0, 5), Vec3::Zero(), 1e-3, kDensity, 0});
  scene.spheres.push_back({Vec3(0, 0, 2.02e-3), Vec3(0, 0, -5), Vec3::Zero(), 1e-3, kDensity, 0});
  scene.duration = 1e-3;
  scene.time_step = time_step;
  return scene;
}

// Multiples of the accepted limit kMaxRayleighFraction.
constexpr double kLimitMultiples[] = {0.05, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0};

TEST(TimeStep, AboveTheAcceptedLimitTheSceneIsRefusedUnlessForced) {
  const double t_r = RayleighTime(1e-3, kDensity, 5e7, 0.15);
  for (double k : kLimitMultiples) {
    SCOPED_TRACE(k);
    SceneDescription scene = TwoSphereScene(k * kMaxRayleighFraction * t_r * (1.0 - 1e-9));
    auto choice = ChooseTimeStep(scene);
    if (k <= 1.0) {
      EXPECT_TRUE(choice.ok());
      continue;
    }
    ASSERT_FALSE(choice.ok());
    EXPECT_EQ(choice.status().code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(Contains(choice.status().message(), "time_step.dt_s"));
    EXPECT_TRUE(Contains(choice.status().message(), "time_step.force"));
    scene.force_time_step = true;
    EXPECT_TRUE(ChooseTimeStep(scene).ok());
  }
}

// 10 m/s head-on impacts (the fastest grain collisions of a shear test are ~1 m/s) and a gas of
// 27 spheres with e = 1, over 0.05 … 2 × the accepted limit: up to the limit restitution and
// energy stay within the stated bounds; beyond it (forced) the run is stable or refused.
TEST(TimeStep, SweepToTwiceTheLimitStableBelowStableOrRefusedAbove) {
  for (double k : kLimitMultiples) {
    SCOPED_TRACE(k);
    const double fraction = k * kMaxRayleighFraction;
    ImpactOptions o;
    o.material = Paper(0.5, 0.4);
    o.normal_speed = 10.0;
    o.tangential_speed = 3.0;
    o.rayleigh_fraction = fraction;
    const ImpactResult r = BinaryImpact(o);
    ASSERT_TRUE(r.status.ok() || k > 1.0) << r.status.message();
    if (r.status.ok()) {
      // bench_accuracy_time_step: the largest restitution error over impact phases is ≈ 0.5 f
      // (0.049 at 0.1 t_R, 0.15 at 0.3 t_R).
      if (k <= 1.0) {
        EXPECT_NEAR(r.restitution, 0.5, 0.6 * fraction * 0.5);
      }
      EXPECT_TRUE(std::isfinite(r.restitution));
    } else {
      EXPECT_EQ(r.status.code(), StatusCode::kFailedPrecondition);
    }

    BoxOptions b;
    b.per_side = 3;
    b.rayleigh_fraction = fraction;
    World gas = BoxOfSpheres(b);
    const double e0 = TotalEnergy(gas);
    double worst = 0.0;
    Status st;
    const int steps = static_cast<int>(3000 * 0.1 / fraction);  // the same simulated time
    for (int s = 0; s < steps && st.ok(); ++s) {
      st = gas.Step();
      if (s % 5 == 0) worst = std::max(worst, std::abs(TotalEnergy(gas) / e0 - 1.0));
    }
    ExpectStableOrClearlyRefused(st, gas);
    if (k <= 1.0) {
      ASSERT_TRUE(st.ok()) << st.message();
      EXPECT_LT(worst, 0.05 * fraction * fraction / 0.09);  // measured ≈ 0.01 at 0.3 t_R
    }
  }
}


// Far beyond the limit (forced): the guards stop the run with a message, never a NaN state.
TEST(TimeStep, FarBeyondTheLimitTheBlowUpIsDetected) {
  for (double fraction : {1.0, 2.0, 5.0}) {
    SCOPED_TRACE(fraction);
    BoxOptions b;
    b.per_side = 3;
    b.rayleigh_fraction = fraction;
    World gas = BoxOfSpheres(b);
    const Status st = RunSteps(gas, 2000);
    ASSERT_FALSE(st.ok());
    ExpectStableOrClearlyRefused(st, gas);
    EXPECT_TRUE(Contains(st.message(), "time step") || Contains(st.message(), "per step") ||
                Contains(st.message(), "not resolved"))
        << st.message();
  }
  // One step carrying the spheres through each other (tunnelling) is caught, not run.
  ImpactOptions o;
  o.normal_speed = 100.0;
  o.rayleigh_fraction = 2.0;
  const ImpactResult r = BinaryImpact(o);
  ASSERT_FALSE(r.status.ok());
  EXPECT_TRUE(Contains(r.status.message(), "more than half the smallest sphere radius"))
      << r.status.message();
}

TEST(TimeStep, AFastWallIsRefusedBeforeSpheresCanPassThroughIt) {
  BoxOptions b;
  b.per_side = 2;
  World gas = BoxOfSpheres(b);
  gas.walls()[5].velocity = Vec3(0, 0, -0.6e-3 / gas.time_step());  // 0.6 mm per step
  const Status st = gas.Step();
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(Contains(st.message(), "wall 'z+'")) << st.message();
  EXPECT_TRUE(Contains(st.message(), "per step")) << st.message();
}

// ---- initial overlaps ------------------------------------------------------------------------

// Two spheres released overlapping by δ0 (e = 1, μ = 0): the stored Hertz energy
// U = 8/15 Y* √R* δ0^{5/2} becomes kinetic, v_rel = √(2U/m*).
TEST(InitialOverlap, UpToHalfARadiusIsSimulatedAndConservesTheStoredEnergy) {
  const double r = 1e-3;
  for (double ratio : {0.1, 0.25, 0.5}) {
    SCOPED_TRACE(ratio);
    Bodies bodies;
    MemberSpheres members;
    AddSphereBody(bodies, members, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), r, kDensity, 0);
    AddSphereBody(bodies, members, Vec3(0, 0, 2 * r - ratio * r), Vec3::Zero(), Vec3::Zero(), r,
                  kDensity, 0);
    WorldSettings s;
    s.time_step = 0.1 * RayleighTime(r, kDensity, 5e7, 0.15);
    s.max_speed = 1000.0;  // the automatic guard would refuse it (next test)
    World world(MaterialTable({Paper(1.0, 0.0)}), std::move(bodies), std::move(members), {}, s);
    const double y_eff = world.materials().pair(0, 0).y_eff;
    const double u = 8.0 / 15.0 * y_eff * std::sqrt(0.5 * r) * std::pow(ratio * r, 2.5);
    const double m_eff = 0.5 * SphereMass(r);
    ASSERT_TRUE(RunSteps(world, 400).ok());
    ASSERT_TRUE(world.Contacts().empty());
    const double v_rel = (world.bodies().velocity[1] - world.bodies().velocity[0]).z();
    EXPECT_NEAR(v_rel, std::sqrt(2.0 * u / m_eff), 5e-3 * v_rel);
  }
}

TEST(InitialOverlap, TheAutomaticSpeedGuardRefusesTheEjectionAndAFullRadiusIsRefusedAtOnce) {
  SceneDescription scene = TwoSphereScene(0.0);
  scene.spheres[0].velocity = scene.spheres[1].velocity = Vec3::Zero();
  scene.spheres[1].position.z() = 1.5e-3;  // overlap 0.5 r
  auto world = BuildWorld(scene);
  ASSERT_TRUE(world.ok());
  Status st = RunSteps(*world, 400);
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(Contains(st.message(), "overlapping initial positions")) << st.message();

  scene.spheres[1].position.z() = 0.9e-3;  // overlap 1.1 r
  auto deep = BuildWorld(scene);
  ASSERT_TRUE(deep.ok());
  st = deep->Step();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(deep->step_count(), 1);
  EXPECT_TRUE(Contains(st.message(), "spheres 0 and 1")) << st.message();
  EXPECT_TRUE(Contains(st.message(), "initial positions overlap")) << st.message();
}

// ---- stiff material --------------------------------------------------------------------------

TEST(StiffMaterial, ImpactsAtE1e11GiveTheInputRestitutionAndTheHertzContactTime) {
  for (double speed : {1.0, 100.0}) {
    SCOPED_TRACE(speed);
    ImpactOptions o;
    o.material = Stiff(1.0, 0.0);
    o.normal_speed = speed;
    const ImpactResult elastic = BinaryImpact(o);
    ASSERT_TRUE(elastic.status.ok()) << elastic.status.message();
    EXPECT_NEAR(elastic.restitution, 1.0, 1e-3);
    const double y_eff = 1e11 / (2.0 * (1.0 - 0.15 * 0.15));
    const double t_c = HertzContactTime(0.5 * SphereMass(1e-3), 0.5e-3, y_eff, speed);
    EXPECT_NEAR(elastic.contact_time, t_c, 3.0 * elastic.time_step);
    o.material = Stiff(0.5, 0.4);
    o.tangential_speed = 0.3 * speed;
    const ImpactResult damped = BinaryImpact(o);
    ASSERT_TRUE(damped.status.ok()) << damped.status.message();
    EXPECT_NEAR(damped.restitution, 0.5, 0.01);
  }
}

// ---- size ratio 20 ---------------------------------------------------------------------------

TEST(SizeRatio, ASmallSphereOnOneTwentyTimesLargerBouncesWithTheInputRestitution) {
  ImpactOptions o;
  o.material = Paper(0.5, 0.4);
  o.radius_i = 0.1e-3;
  o.radius_j = 2e-3;
  o.normal_speed = 1.0;
  o.tangential_speed = 0.5;
  const ImpactResult r = BinaryImpact(o);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_NEAR(r.restitution, 0.5, 0.01);
}

// A 0.1 mm sphere resting on a 2 mm sphere resting on the floor, under gravity: the static
// Hertz overlap δ = (3 F / (4 Y* √R*))^{2/3} for F = m g at the top contact and (m1 + m2) g at
// the floor, reached without creep.
TEST(SizeRatio, AStackOfSizeRatio20ComesToTheStaticHertzOverlaps) {
  const double r_small = 0.1e-3, r_big = 2e-3, g = 9.81;
  const Material mat = Paper(0.3, 0.4);
  Bodies bodies;
  MemberSpheres members;
  AddSphereBody(bodies, members, Vec3(0, 0, r_big), Vec3::Zero(), Vec3::Zero(), r_big, kDensity, 0);
  AddSphereBody(bodies, members, Vec3(0, 0, 2 * r_big + r_small), Vec3::Zero(), Vec3::Zero(),
                r_small, kDensity, 0);
  WorldSettings s;
  s.gravity = Vec3(0, 0, -g);
  s.time_step = 0.1 * RayleighTime(r_small, kDensity, mat.youngs_modulus_pa, mat.poisson_ratio);
  s.max_speed = 1.0;
  World world(MaterialTable({mat}), std::move(bodies), std::move(members),
              {Plane(Vec3::Zero(), Vec3::UnitZ(), "floor")}, s);
  ASSERT_TRUE(RunSteps(world, 20000).ok());
  const double y_eff = world.materials().pair(0, 0).y_eff;
  auto hertz_overlap = [&](double force, double r_eff) {
    return std::pow(3.0 * force / (4.0 * y_eff * std::sqrt(r_eff)), 2.0 / 3.0);
  };
  const double m_small = SphereMass(r_small), m_big = SphereMass(r_big);
  const Vec3* x = world.bodies().position.data();
  const double floor_overlap = r_big - x[0].z();
  const double top_overlap = r_big + r_small - (x[1] - x[0]).norm();
  EXPECT_NEAR(floor_overlap, hertz_overlap((m_small + m_big) * g, r_big), 2e-3 * floor_overlap);
  EXPECT_NEAR(top_overlap, hertz_overlap(m_small * g, r_small * r_big / (r_small + r_big)),
              2e-3 * top_overlap);
  EXPECT_NEAR(world.wall_forces()[0].z(), -(m_small + m_big) * g, 1e-3 * (m_small + m_big) * g);
}

// ---- very elongated clumps -------------------------------------------------------------------

World RodWorld(const RodShape& rod, const std::vector<Vec3>& positions, const std::vector<Quat>& q,
               const std::vector<Vec3>& velocities, const Material& mat, const Vec3& gravity,
               std::vector<Wall> walls) {
  Bodies bodies;
  MemberSpheres members;
  for (size_t b = 0; b < positions.size(); ++b) {
    AddClumpBody(bodies, members, positions[b], velocities[b], Vec3::Zero(), q[b], rod.mass,
                 rod.volume, rod.inertia, rod.offsets, rod.radii, 0);
  }
  WorldSettings s;
  s.gravity = gravity;
  s.time_step = 0.1 * RayleighTime(rod.radii[0], rod.mass / rod.volume, mat.youngs_modulus_pa,
                                   mat.poisson_ratio);
  s.max_speed = 20.0;
  return World(MaterialTable({mat}), std::move(bodies), std::move(members), std::move(walls), s);
}

// A rod of aspect ratio 10 (19 members of 0.5 mm, pitch 0.5 mm) dropped tilted comes to rest
// lying flat: every member on the floor, the floor carrying the weight.
TEST(ElongatedClumps, ARodOfAspectRatio10DroppedTiltedComesToRestLyingFlat) {
  const RodShape rod = Rod(19, 0.5e-3, 0.5e-3);
  const Quat tilt(Eigen::AngleAxisd(0.5, Vec3::UnitY()));
  World world = RodWorld(rod, {Vec3(0, 0, 4e-3)}, {tilt}, {Vec3(0.05, 0, 0)}, Paper(0.3, 0.4),
                         Vec3(0, 0, -9.81), {Plane(Vec3::Zero(), Vec3::UnitZ(), "floor")});
  ASSERT_TRUE(RunSteps(world, 60000).ok());
  EXPECT_TRUE(AllFinite(world));
  const Vec3* x = world.sphere_positions();
  for (Index m = 0; m < world.members().size(); ++m) EXPECT_NEAR(x[m].z(), 0.5e-3, 0.01e-3);
  EXPECT_LT(world.TranslationalKineticEnergy() + world.RotationalKineticEnergy(),
            1e-6 * rod.mass * 9.81 * 4e-3);
  EXPECT_NEAR(world.wall_forces()[0].z(), -rod.mass * 9.81, 1e-3 * rod.mass * 9.81);
}

// Eight such rods thrown in a closed box with e = 1, μ = 0: total energy conserved.
TEST(ElongatedClumps, RodsInAClosedBoxConserveEnergy) {
  const RodShape rod = Rod(19, 0.5e-3, 0.5e-3);
  std::vector<Vec3> x, v;
  std::vector<Quat> q;
  std::mt19937 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int k = 0; k < 8; ++k) {  // two layers of four, 5 mm apart, slightly turned
    x.emplace_back(12e-3, 4.5e-3 + 5e-3 * (k % 4), 7e-3 + 10e-3 * (k / 4));
    q.push_back(Quat(Eigen::AngleAxisd(0.2 * (k % 3 - 1), Vec3::UnitZ())));
    v.emplace_back(n01(rng), n01(rng), n01(rng));
  }
  World world = RodWorld(rod, x, q, v, Paper(1.0, 0.0), Vec3::Zero(), ClosedBox(24e-3));
  const double e0 = TotalEnergy(world);
  double worst = 0.0;
  int contact_steps = 0;
  for (int s = 0; s < 6000; ++s) {
    const Status st = world.Step();
    ASSERT_TRUE(st.ok()) << st.message();
    if (s % 10 == 0) {
      worst = std::max(worst, std::abs(TotalEnergy(world) / e0 - 1.0));
      contact_steps += world.Contacts().empty() ? 0 : 1;
    }
  }
  EXPECT_GT(contact_steps, 20);  // the rods did collide (with each other or the walls)
  EXPECT_LT(worst, 2e-3);
}

// ---- resting bed ------------------------------------------------------------------------------

// 64 spheres (radii 0.67–1 mm) settled in a box under gravity (e = 0.3, μ = 0.4, CDT rolling
// resistance μr = 0.1), then many more steps: no energy creep (the kinetic energy stays at the
// level of the CDT jitter and does not grow, the bed does not rise), nothing moves, and the walls
// carry the weight. Without rolling resistance spheres on the floor keep rolling freely (pure
// rolling dissipates nothing), which is physics, not creep (docs/stability.md).
BoxOptions RestingBedOptions() {
  BoxOptions b;
  b.material = Paper(0.3, 0.4);
  b.per_side = 4;
  b.spacing = 2.02e-3;
  b.speed = 0.05;
  b.radius_ratio = 1.5;
  b.gravity = Vec3(0, 0, -9.81);
  b.rolling_friction = 0.1;
  b.rayleigh_fraction = 0.2;
  return b;
}

double PotentialEnergy(const World& w) {
  double pe = 0.0;
  for (Index i = 0; i < w.bodies().size(); ++i) pe += w.bodies().mass[i] * 9.81 * w.bodies().position[i].z();
  return pe;
}

TEST(RestingBed, ASettledBedStaysAtRestWithoutEnergyCreep) {
  World bed = BoxOfSpheres(RestingBedOptions());
  ASSERT_TRUE(RunSteps(bed, 50000).ok());
  const std::vector<Vec3> settled = bed.bodies().position;
  double mass = 0.0;
  for (double m : bed.bodies().mass) mass += m;
  const double energy_scale = mass * 9.81 * 1e-3;  // lifting the bed by one radius
  const double pe0 = PotentialEnergy(bed);
  double ke_first = 0.0, ke_second = 0.0, carried = 0.0;
  const int steps = 20000;
  for (int s = 0; s < steps; ++s) {
    ASSERT_TRUE(bed.Step().ok());
    // Floor and side walls (wall friction carries part of the weight), mean over the steps.
    for (const Vec3& f : bed.wall_forces()) carried -= f.z() / steps;
    const double ke = bed.TranslationalKineticEnergy() + bed.RotationalKineticEnergy();
    double& window = s < steps / 2 ? ke_first : ke_second;
    window = std::max(window, ke);
  }
  // Measured: ≈ 3e-10 M g r (the CDT torque flips with ω at rest), flat over 1e6 steps (bench).
  EXPECT_LT(ke_first, 1e-8 * energy_scale);
  EXPECT_LT(ke_second, 2.0 * ke_first + 1e-12 * energy_scale);
  EXPECT_LT(PotentialEnergy(bed) - pe0, 1e-9 * energy_scale);
  double moved = 0.0;
  for (Index i = 0; i < bed.bodies().size(); ++i) {
    moved = std::max(moved, (bed.bodies().position[i] - settled[i]).norm());
  }
  EXPECT_LT(moved, 1e-2 * 0.67e-3);  // 1 % of the smallest radius
  EXPECT_NEAR(carried, mass * 9.81, 1e-4 * mass * 9.81);
}

// ---- 100 m/s impacts --------------------------------------------------------------------------

TEST(HighSpeed, HundredMetresPerSecondIsSimulatedOnStiffSandAndRefusedOnSoft) {
  for (bool wall : {false, true}) {
    SCOPED_TRACE(wall);
    ImpactOptions o;
    o.wall = wall;
    o.normal_speed = 100.0;
    o.material = Stiff(0.5, 0.4);
    o.tangential_speed = 20.0;
    const ImpactResult stiff = BinaryImpact(o);
    ASSERT_TRUE(stiff.status.ok()) << stiff.status.message();
    EXPECT_NEAR(stiff.restitution, 0.5, 0.01);
    EXPECT_LT(stiff.max_overlap, 0.2 * 1e-3);
    // E = 5e7 Pa: the Hertz overlap would exceed the radius; refused with what to change.
    o.material = Paper(0.5, 0.4);
    const ImpactResult soft = BinaryImpact(o);
    ASSERT_FALSE(soft.status.ok());
    EXPECT_EQ(soft.status.code(), StatusCode::kFailedPrecondition);
    EXPECT_TRUE(Contains(soft.status.message(), "contact not resolved")) << soft.status.message();
    EXPECT_TRUE(Contains(soft.status.message(), wall ? "wall 'floor'" : "spheres 0 and 1"));
    EXPECT_TRUE(Contains(soft.status.message(), "youngs_modulus_pa"));
  }
}

// ---- energy bookkeeping ----------------------------------------------------------------------

// e = 1, μ = 0, a closed box of 64 spheres (about one contact per sphere at any time): kinetic
// plus stored elastic energy is conserved; the error of velocity Verlet oscillates (no drift).
TEST(EnergyBookkeeping, AClosedBoxOfElasticSpheresConservesTotalEnergy) {
  BoxOptions b;
  b.per_side = 4;
  b.spacing = 2.1e-3;
  b.radius_ratio = 1.3;
  World gas = BoxOfSpheres(b);
  const double e0 = TotalEnergy(gas);
  double worst = 0.0, drift_first = 0.0, drift_last = 0.0;
  const int steps = 30000;
  for (int s = 0; s < steps; ++s) {
    ASSERT_TRUE(gas.Step().ok());
    if (s % 10) continue;
    const double err = TotalEnergy(gas) / e0 - 1.0;
    worst = std::max(worst, std::abs(err));
    if (s < steps / 10) drift_first += err;
    if (s >= steps - steps / 10) drift_last += err;
  }
  // Stated bound at the default step 0.1 t_R (bench: the same bound holds over 1e6 steps).
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(std::abs(drift_last - drift_first) / (steps / 100.0), 1e-3);
}

}  // namespace
}  // namespace graindem
