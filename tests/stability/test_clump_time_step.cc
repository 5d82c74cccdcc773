// The contact time-step rule for rigid clumps (docs/engine.md, "The contact rule for clumps";
// docs/stability.md, "Clumps: the contact rule"): its analysis against closed forms, and the
// impacts, the elastic clump gas and the step sweep at the step it chooses. Longer sweeps and the
// side-by-side tables: bench/accuracy_clump_time_step.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/stability/clump_step_scenes.h"

namespace graindem::stability {
namespace {

ContactStepBody SphereBody(double radius) {
  ContactStepBody b;
  b.mass = SphereMass(radius);
  b.inertia = Vec3::Constant(0.4 * b.mass * radius * radius);
  b.offsets = {Vec3::Zero()};
  b.radii = {radius};
  b.body = 0;
  b.first_member = 0;
  return b;
}

// A sphere on a wall: ω² = Sn/m_eff with Sn = 2Y*√(rδ) at the Hertz overlap of an impact at v,
// δ = (15 m v²/(16 Y* √r))^{2/5}; frictionless m_eff = m, with friction the tangential mode
// m_eff = m / (3.5 St/Sn) (1/m + r²/I = 3.5/m at the contact point) when it is the stiffer.
TEST(ClumpTimeStep, TheAnalysisOfASphereOnAWallIsTheClosedForm) {
  const double r = 1e-3, v = 2.0;
  for (double mu : {0.0, 0.4}) {
    const MaterialTable table({Stiff(0.5, mu)});
    ContactLoad load;
    load.impact_speed = v;
    load.wall_materials = {0};
    const ContactStepBody b = SphereBody(r);
    const LimitingContact c = StiffestContact({b}, table, load);
    const PairCoefficients& p = table.pair(0, 0);
    const double delta = std::pow(15.0 * b.mass * v * v / (16.0 * p.y_eff * std::sqrt(r)), 0.4);
    const double sn = 2.0 * p.y_eff * std::sqrt(r * delta);
    const double s = mu > 0.0 ? p.sqrt_st_over_sn * p.sqrt_st_over_sn : 0.0;
    const double compliance = std::max(1.0, 3.5 * s) / b.mass;
    ASSERT_TRUE(c.wall);
    EXPECT_NEAR(c.overlap, delta, 1e-12 * delta);
    EXPECT_NEAR(c.stiffness, sn, 1e-12 * sn);
    EXPECT_NEAR(c.m_eff, 1.0 / compliance, 1e-9 / compliance);
    const double omega = std::sqrt(sn * compliance);
    const double zeta = std::sqrt(5.0 / 6.0) * -p.beta * std::sqrt(b.mass * compliance);
    EXPECT_NEAR(c.omega, omega, 1e-9 * omega);
    EXPECT_NEAR(c.critical_step, 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta),
                1e-9 * c.critical_step);
  }
  // The normal mode at the largest overlap against the Hertz contact time at that speed:
  // t_c ω = 2.868 √2 (15/16)^{1/10} ≈ 4.03 for any mass, radius, stiffness and speed, so a
  // step of f (2/ω) resolves an elastic impact by 2.01/f steps.
  const MaterialTable elastic({Stiff(1.0, 0.0)});
  for (double speed : {0.1, 10.0}) {
    ContactLoad load;
    load.impact_speed = speed;
    load.wall_materials = {0};
    const ContactStepBody b = SphereBody(r);
    const LimitingContact c = StiffestContact({b}, elastic, load);
    const double t_c = HertzContactTime(b.mass, r, elastic.pair(0, 0).y_eff, speed);
    EXPECT_NEAR(t_c * c.omega, 2.868 * std::sqrt(2.0) * std::pow(15.0 / 16.0, 0.1), 1e-3);
  }
}

// A small member at a lever arm L from the centre of mass: its contact compliance includes the
// rotation, 1/m_eff = 1/m + L²/I about the softest axis perpendicular to the lever arm.
TEST(ClumpTimeStep, AnEccentricMemberIsLighterByTheRotation) {
  const double lever = 2e-3, m = 1e-5;
  ContactStepBody b;
  b.mass = m;
  b.inertia = Vec3(4e-12, 1e-11, 2e-11);
  b.offsets = {Vec3(lever, 0, 0)};
  b.radii = {1e-9};  // a point: the lever arm is the offset
  const MaterialTable table({Stiff(1.0, 0.0)});
  ContactLoad load;
  load.impact_speed = 1.0;
  load.wall_materials = {0};
  const LimitingContact c = StiffestContact({b}, table, load);
  // Normals perpendicular to x turn the body about y or z; the softer is y (I = 1e-11).
  const double expected = 1.0 / m + lever * lever / 1e-11;
  EXPECT_NEAR(1.0 / c.m_eff, expected, 1e-3 * expected);
}

// Plain spheres keep the Rayleigh rule bit for bit under kAuto; a clump scene gets the contact
// rule and a report naming the contact.
TEST(ClumpTimeStep, AutoKeepsTheRayleighRuleForSpheresAndNamesTheContactForClumps) {
  SceneDescription spheres;
  spheres.materials = {Paper(0.5, 0.4)};
  spheres.spheres = {{Vec3(0, 0, 1e-3), Vec3(0, 0, -1), Vec3::Zero(), 1e-3, kDensity, 0},
                     {Vec3(0, 0, 4e-3), Vec3::Zero(), Vec3::Zero(), 0.7e-3, kDensity, 0}};
  spheres.walls = {Plane(Vec3::Zero(), Vec3::UnitZ(), "floor")};
  spheres.duration = 1e-3;
  const TimeStepChoice rayleigh = ChooseTimeStep(spheres).value();
  spheres.time_step_rule = TimeStepRule::kAuto;
  const TimeStepChoice automatic = ChooseTimeStep(spheres).value();
  EXPECT_EQ(automatic.rule, TimeStepRule::kRayleigh);
  EXPECT_EQ(automatic.time_step, rayleigh.time_step);
  EXPECT_EQ(automatic.Describe(), rayleigh.Describe());

  ClumpImpactOptions o;
  SceneDescription clumps = ClumpImpactScene(o);
  clumps.time_step_rule = TimeStepRule::kAuto;
  const TimeStepChoice c = ChooseTimeStep(clumps).value();
  EXPECT_EQ(c.rule, TimeStepRule::kContact);
  EXPECT_EQ(c.contact.member_a, kEccentricBump);  // the eccentric 0.1 mm bump on the floor
  EXPECT_TRUE(c.contact.wall);
  const std::string line = c.Describe();
  for (const char* word : {"contact rule", "t_crit", "member sphere 3", "against a wall",
                           "R* =", "m_eff =", "overlap", "t_R ="}) {
    EXPECT_NE(line.find(word), std::string::npos) << word << " not in: " << line;
  }
  EXPECT_GT(c.time_step, 5.0 * c.rayleigh_time * kDefaultRayleighFraction);
}

// Impacts on the eccentric and the central bump, against a wall and a second clump, at 0.1, 1
// and 10 m/s, e = 0.3 and 0.9, at the contact rule's step: the normal restitution at the contact
// point and the kinetic energy after the impact agree with the same impact at a 10× smaller
// step, and the step is several times the Rayleigh rule's.
TEST(ClumpTimeStep, ImpactsAtTheContactRuleMatchTheConvergedImpact) {
  for (bool wall : {true, false}) {
    for (bool eccentric : {true, false}) {
      for (double v : {0.1, 1.0, 10.0}) {
        for (double e : {0.3, 0.9}) {
          ClumpImpactOptions o;
          o.wall = wall;
          o.eccentric = eccentric;
          o.speed = v;
          o.material = Stiff(e, 0.0);
          const ClumpImpactResult r = RunClumpImpact(o);
          ASSERT_TRUE(r.status.ok()) << r.status.message();
          o.rule = StepRule::kGiven;
          o.time_step = 0.1 * r.time_step;
          const ClumpImpactResult ref = RunClumpImpact(o);
          ASSERT_TRUE(ref.status.ok()) << ref.status.message();
          SCOPED_TRACE(std::string(wall ? "wall " : "clump ") +
                       (eccentric ? "eccentric " : "central ") + std::to_string(v) + " m/s e " +
                       std::to_string(e));
          EXPECT_NEAR(r.restitution, ref.restitution, 0.01);
          EXPECT_NEAR(r.kinetic_ratio, ref.kinetic_ratio, 3e-3);
          EXPECT_GE(r.contact_steps, 30);
          EXPECT_GT(r.time_step, 4.0 * kDefaultRayleighFraction * r.choice.rayleigh_time);
          if (!eccentric) {
            EXPECT_NEAR(ref.restitution, e, 0.002);  // central: the input e
          }
        }
      }
    }
  }
}

// The elastic clump gas (27 clumps with spin, e = 1, μ = 0, closed box): total energy conserved
// over 20 000 steps of the contact rule, with collisions.
TEST(ClumpTimeStep, AnElasticClumpGasConservesEnergyAtTheContactRule) {
  ClumpGasOptions o;
  const ClumpGasResult r = RunClumpGas(o, 20000, 20);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_GT(r.contact_samples, 100);
  EXPECT_LT(r.worst_energy_error, 2e-3);
  EXPECT_EQ(r.choice.rule, TimeStepRule::kContact);
}

// A given step above 0.3 t_crit is refused unless forced; up to it the gas stays within its
// energy bound; far beyond it the guards stop the run.
TEST(ClumpTimeStep, SweepStableUpToTheLimitRefusedAboveAndStoppedFarBeyond) {
  ClumpGasOptions o;
  const TimeStepChoice base = ChooseTimeStep(ClumpGasScene(o)).value();
  const double t_crit = base.contact.critical_step;
  SceneDescription refused = ClumpGasScene(o);
  refused.time_step = 0.31 * t_crit;
  const StatusOr<TimeStepChoice> no = ChooseTimeStep(refused);
  ASSERT_FALSE(no.ok());
  EXPECT_NE(no.status().message().find("time_step.dt_s"), std::string::npos);
  EXPECT_NE(no.status().message().find("time_step.force"), std::string::npos);
  refused.time_step = 0.29 * t_crit;
  EXPECT_TRUE(ChooseTimeStep(refused).ok());

  for (double k : {0.1, 0.2, 0.3}) {
    o.rule = StepRule::kGiven;
    o.time_step = k * t_crit;
    const ClumpGasResult r =
        RunClumpGas(o, static_cast<std::int64_t>(std::llround(4000 * 0.1 / k)), 5);
    ASSERT_TRUE(r.status.ok()) << k << ": " << r.status.message();
    EXPECT_LT(r.worst_energy_error, 2e-2 * k / 0.3) << k;
  }
  o.time_step = 20.0 * t_crit;
  const ClumpGasResult far = RunClumpGas(o, 2000, 1);
  EXPECT_FALSE(far.status.ok());
}

}  // namespace
}  // namespace graindem::stability
