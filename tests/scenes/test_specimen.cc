// Specimen generation: insertion without overlaps, the size distribution by number and by
// mass, frictionless consolidation to the target stress and a dense random packing, the servo
// holding a constant target, input validation and the specimen file.
//
// Speed knobs (docs/direct-shear.md): 200–500 spheres in 8–11 mm boxes, walls approaching at
// 0.2 m/s, time step 0.2 t_R. Each consolidation takes well under a second in Release.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "engine/io/specimen_file.h"
#include "engine/scenes/servo.h"
#include "engine/scenes/specimen.h"
#include "engine/scenes/stage.h"
#include "tests/scenes/specimen_test_options.h"

namespace graindem {
namespace {

using testing::SmallSpecimen;

TEST(Insertion, NoOverlapsAndEveryParticleInsideTheBox) {
  SpecimenOptions o = SmallSpecimen(400, 10e-3, 30e-3, 50e3);
  auto s = InsertLooseSample(o);
  ASSERT_TRUE(s.ok()) << s.status().message();
  const auto& x = s->bodies.position;
  const auto& r = s->members.radius;
  ASSERT_EQ(s->bodies.size(), 400);
  for (size_t i = 0; i < x.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double len = k == 2 ? o.height_m : o.box_x_m;
      EXPECT_GE(x[i][k], r[i]);
      EXPECT_LE(x[i][k], len - r[i]);
    }
    for (size_t j = 0; j < i; ++j) EXPECT_GE((x[i] - x[j]).norm(), r[i] + r[j]);
    EXPECT_GE(2.0 * r[i], o.sizes.diameter_min_m);
    EXPECT_LE(2.0 * r[i], o.sizes.diameter_max_m);
    EXPECT_NEAR(s->body_volume_m3[i], 4.0 / 3.0 * std::numbers::pi * r[i] * r[i] * r[i], 1e-20);
  }
  // Same seed, same sample.
  auto again = InsertLooseSample(o);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->bodies.position, s->bodies.position);
}

TEST(Insertion, BodiesAlongTheCurveAreTheSameParticlesNumberedByPlace) {
  SpecimenOptions o = SmallSpecimen(400, 10e-3, 30e-3, 50e3);
  o.body_order = BodyOrder::kInsertion;
  auto inserted = InsertLooseSample(o);
  o.body_order = BodyOrder::kSpaceFillingCurve;
  auto curve = InsertLooseSample(o);
  ASSERT_TRUE(inserted.ok() && curve.ok());
  ASSERT_EQ(curve->bodies.size(), inserted->bodies.size());
  // The same particles at the same places with the same orientations: each body along the curve
  // is one inserted body, used once.
  std::vector<bool> used(static_cast<size_t>(inserted->bodies.size()), false);
  for (Index b = 0; b < curve->bodies.size(); ++b) {
    Index match = -1;
    for (Index a = 0; a < inserted->bodies.size(); ++a) {
      if (inserted->bodies.position[a] == curve->bodies.position[b]) match = a;
    }
    ASSERT_GE(match, 0) << "body " << b;
    EXPECT_FALSE(used[static_cast<size_t>(match)]);
    used[static_cast<size_t>(match)] = true;
    EXPECT_EQ(curve->bodies.mass[b], inserted->bodies.mass[match]);
    EXPECT_EQ(curve->members.radius[b], inserted->members.radius[match]);
    EXPECT_EQ(curve->bodies.orientation[b].coeffs(), inserted->bodies.orientation[match].coeffs());
    EXPECT_EQ(curve->body_volume_m3[b], inserted->body_volume_m3[match]);
  }
  // Numbered by place: consecutive bodies are neighbours in space. As inserted (random places)
  // the mean distance between bodies b and b + 1 is about a third of the box; along the curve it
  // is a few diameters.
  const auto mean_step = [](const Bodies& bodies) {
    double sum = 0.0;
    for (Index b = 1; b < bodies.size(); ++b) {
      sum += (bodies.position[b] - bodies.position[b - 1]).norm();
    }
    return sum / static_cast<double>(bodies.size() - 1);
  };
  EXPECT_GT(mean_step(inserted->bodies), 5e-3);
  EXPECT_LT(mean_step(curve->bodies), 0.4 * mean_step(inserted->bodies));
}

// Two overlapping spheres of radius a at ±a/2 along the body x axis, with a given volume and
// principal moments (standing in for a template's exact particle values).
class DumbbellSource final : public ShapeSource {
 public:
  std::string name() const override { return "dumbbell"; }
  ParticleShape Make(double d, std::mt19937_64&) const override {
    ParticleShape p;
    p.name = "dumbbell";
    const double a = 0.4 * d;
    p.members = {Sphere{Vec3(-0.5 * a, 0, 0), a}, Sphere{Vec3(0.5 * a, 0, 0), a}};
    p.volume_m3 = std::numbers::pi / 6.0 * d * d * d;
    p.principal_moments_per_density = Vec3(1.0, 2.0, 2.0) * 1e-3 * std::pow(d, 5);
    p.bounding_radius_m = 1.5 * a;
    return p;
  }
};

TEST(Insertion, ClumpsCarryTheShapeVolumeAndInertiaAndUniformOrientations) {
  SpecimenOptions o = SmallSpecimen(300, 15e-3, 40e-3, 50e3);
  o.shape_source = std::make_shared<DumbbellSource>();
  auto s = InsertLooseSample(o);
  ASSERT_TRUE(s.ok()) << s.status().message();
  ASSERT_EQ(s->bodies.size(), 300);
  ASSERT_EQ(s->members.size(), 600);
  double mean_axis_z2 = 0.0;
  Vec3 mean_axis = Vec3::Zero();
  for (Index b = 0; b < s->bodies.size(); ++b) {
    const auto i = static_cast<size_t>(b);
    const auto m0 = static_cast<size_t>(s->bodies.first_member[i]);
    const double a = s->members.radius[m0];
    const double d = a / 0.4;
    EXPECT_NEAR(s->body_volume_m3[i], std::numbers::pi / 6.0 * d * d * d, 1e-15 * d * d * d);
    EXPECT_NEAR(s->bodies.mass[i], s->body_volume_m3[i] * o.density_kg_m3, 1e-12 * s->bodies.mass[i]);
    EXPECT_NEAR(s->bodies.inertia[i].y(), 2e-3 * std::pow(d, 5) * o.density_kg_m3,
                1e-9 * s->bodies.inertia[i].y());
    EXPECT_EQ(s->members.offset[m0], Vec3(-0.5 * a, 0, 0));
    const Vec3 axis = s->bodies.orientation[i] * Vec3::UnitX();
    mean_axis += axis / 300.0;
    mean_axis_z2 += axis.z() * axis.z() / 300.0;
    // No member overlaps a member of another body (clumps are inserted member against member,
    // docs/direct-shear.md).
    const auto at = [&](size_t body, size_t m) {
      return Vec3(s->bodies.position[body] + s->bodies.orientation[body] * s->members.offset[m]);
    };
    for (Index c = 0; c < b; ++c) {
      const auto j = static_cast<size_t>(c);
      for (size_t mi = m0; mi < m0 + 2; ++mi) {
        const auto mj0 = static_cast<size_t>(s->bodies.first_member[j]);
        for (size_t mj = mj0; mj < mj0 + 2; ++mj) {
          EXPECT_GE((at(i, mi) - at(j, mj)).norm(), s->members.radius[mi] + s->members.radius[mj]);
        }
      }
    }
  }
  // Uniform orientations: the body axis averages to 0 and ⟨n_z²⟩ = 1/3 (standard errors for
  // 300 draws: 0.033 and 0.017).
  EXPECT_LT(mean_axis.norm(), 0.15);
  EXPECT_NEAR(mean_axis_z2, 1.0 / 3.0, 0.06);
}

double MassFractionBelow(const LooseSample& s, double d) {
  double below = 0.0, total = 0.0;
  for (size_t i = 0; i < s.body_volume_m3.size(); ++i) {
    total += s.body_volume_m3[i];
    if (2.0 * s.members.radius[i] < d) below += s.body_volume_m3[i];
  }
  return below / total;
}

TEST(Insertion, SizeDistributionByNumberAndByMass) {
  // Uniform 1–2 mm. By number: mean d = 1.5 mm, mass below 1.5 mm = (1.5⁴ − 1)/(2⁴ − 1) = 0.271.
  // By mass: mass below 1.5 mm = 0.5, number density ∝ d⁻³ so mean d = 4/3 mm.
  SpecimenOptions o = SmallSpecimen(4000, 40e-3, 40e-3, 50e3);
  auto by_number = InsertLooseSample(o);
  ASSERT_TRUE(by_number.ok());
  o.sizes.basis = SizeBasis::kByMass;
  auto by_mass = InsertLooseSample(o);
  ASSERT_TRUE(by_mass.ok());
  auto mean_d = [](const LooseSample& s) {
    double sum = 0.0;
    for (double r : s.members.radius) sum += 2.0 * r;
    return sum / static_cast<double>(s.members.radius.size());
  };
  EXPECT_NEAR(mean_d(by_number.value()), 1.5e-3, 0.015e-3);
  EXPECT_NEAR(MassFractionBelow(by_number.value(), 1.5e-3), 0.271, 0.02);
  EXPECT_NEAR(mean_d(by_mass.value()), 4.0 / 3.0 * 1e-3, 0.015e-3);
  EXPECT_NEAR(MassFractionBelow(by_mass.value(), 1.5e-3), 0.5, 0.02);
}

TEST(Insertion, TotalMassIsMetToWithinOneParticle) {
  SpecimenOptions o = SmallSpecimen(0, 10e-3, 30e-3, 50e3);
  o.total_mass_kg = 1e-3;  // 1 g
  auto s = InsertLooseSample(o);
  ASSERT_TRUE(s.ok());
  double mass = 0.0;
  for (double m : s->bodies.mass) mass += m;
  const double largest = 2600.0 * std::numbers::pi / 6.0 * 8e-9;
  EXPECT_LE(std::abs(mass - o.total_mass_kg), 0.5 * largest);
}

TEST(SpecimenOptions, BadInputNamesTheFieldAndItsRange) {
  SpecimenOptions o = SmallSpecimen(100, 10e-3, 30e-3, 50e3);
  o.sizes.diameter_max_m = 0.5e-3;
  Status s = ValidateSpecimenOptions(o);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("specimen.sizes.diameter_max_m"), std::string::npos);
  EXPECT_NE(s.message().find("allowed range"), std::string::npos);
  o = SmallSpecimen(100, 10e-3, 30e-3, -1.0);
  EXPECT_NE(ValidateSpecimenOptions(o).message().find("consolidation.target_stress_pa"),
            std::string::npos);
  o = SmallSpecimen(100, 10e-3, 30e-3, 50e3);
  o.consolidation.servo.gain_fraction = 1.5;
  EXPECT_NE(ValidateSpecimenOptions(o).message().find("consolidation.servo.gain_fraction"),
            std::string::npos);
  // Too many particles for the box: a clear error, not an endless loop.
  o = SmallSpecimen(2000, 8e-3, 8e-3, 50e3);
  o.insertion_attempts = 50;
  auto crowded = InsertLooseSample(o);
  ASSERT_FALSE(crowded.ok());
  EXPECT_NE(crowded.status().message().find("insertion_attempts"), std::string::npos);
}

// Solid fraction of the spheres inside the box `lo`–`hi`, sampled on a regular grid of points:
// the bulk packing, away from the wall layers where the packing is looser.
double SolidFraction(const Specimen& sp, const Vec3& lo, const Vec3& hi, int n) {
  std::int64_t inside = 0, total = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      for (int c = 0; c < n; ++c) {
        const Vec3 p = lo + Vec3((a + 0.5) / n, (b + 0.5) / n, (c + 0.5) / n).cwiseProduct(hi - lo);
        ++total;
        for (Index i = 0; i < sp.bodies.size(); ++i) {
          const double r = sp.members.radius[static_cast<size_t>(i)];
          if ((p - sp.bodies.position[static_cast<size_t>(i)]).squaredNorm() < r * r) {
            ++inside;
            break;
          }
        }
      }
    }
  }
  return static_cast<double>(inside) / static_cast<double>(total);
}

TEST(Consolidation, FrictionlessCompactionReachesTargetAndADenseRandomPacking) {
  const double target = 50e3;
  auto sp = MakeSpecimen(SmallSpecimen(500, 11e-3, 30e-3, target));
  ASSERT_TRUE(sp.ok()) << sp.status().message();
  const SpecimenState& s = sp->state;
  EXPECT_TRUE(s.equilibrium);
  EXPECT_NEAR(s.top_stress_pa, target, 0.01 * target);
  // Bottom carries the top load plus the specimen's weight.
  double mass = 0.0;
  for (double m : sp->bodies.mass) mass += m;
  EXPECT_NEAR(s.bottom_stress_pa - s.top_stress_pa, mass * 9.81 / (11e-3 * 11e-3),
              0.01 * target);
  EXPECT_LT(s.unbalanced_force_ratio, 0.01);
  EXPECT_LT(s.kinetic_energy_ratio, 1e-4);
  // Frictionless spheres are isostatic at jamming: Z_m ≈ 6 (fewer contacts near the walls).
  EXPECT_GT(s.coordination.z_mechanical, 5.5);
  EXPECT_LT(s.coordination.z_mechanical, 6.6);
  // Frictionless polydisperse spheres: random close packing φ ≈ 0.64–0.67 (e ≈ 0.49–0.56) for
  // rigid grains. These grains are soft (Y = 50 MPa): at 50 kPa the mean contact overlap is a
  // few per cent of the diameter, which packs the bulk further to φ ≈ 0.68–0.71 (measured
  // e_bulk = 0.44). The whole box, with its looser wall layers (~5 d wide here), has a larger e.
  const double d = 2e-3;
  const double z0 = sp->walls[kSpecimenBottom].point.z(), z1 = sp->walls[kSpecimenTop].point.z();
  const double phi = SolidFraction(sp.value(), Vec3(d, d, z0 + d), Vec3(11e-3 - d, 11e-3 - d, z1 - d), 40);
  const double e_bulk = 1.0 / phi - 1.0;
  EXPECT_GT(e_bulk, 0.38);
  EXPECT_LT(e_bulk, 0.56);
  EXPECT_GT(s.void_ratio, e_bulk);
  EXPECT_LT(s.void_ratio, 0.70);
  // Solid volume from the body volumes, void ratio from the wall gap.
  EXPECT_NEAR(s.void_ratio, 11e-3 * 11e-3 * s.height_m / s.solid_volume_m3 - 1.0, 1e-12);
  // Frictionless: a higher stress packs denser.
  auto dense = MakeSpecimen(SmallSpecimen(500, 11e-3, 30e-3, 4.0 * target));
  ASSERT_TRUE(dense.ok());
  EXPECT_LT(dense->state.void_ratio, s.void_ratio);
}

// A consolidation to a higher target goes on from the end of a lower one's approach (the walls
// close alike until the stress reaches the target) with the same specimen, bit for bit, as from
// its start; an approach that already reached the target, or of another step, is not taken.
TEST(Consolidation, GoesOnFromALowerTargetsApproachBitForBit) {
  SpecimenOptions low = SmallSpecimen(200, 8e-3, 25e-3, 20e3);
  auto sample = InsertLooseSample(low);
  ASSERT_TRUE(sample.ok());
  std::shared_ptr<const ApproachSnapshot> end;
  low.approach_end = [&end](std::shared_ptr<const ApproachSnapshot> s) { end = std::move(s); };
  auto a = ConsolidateSpecimen(sample.value(), low);
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_NE(end, nullptr);
  EXPECT_FALSE(end->state.servo_on);
  EXPECT_GE(end->stress_pa, 20e3);
  EXPECT_EQ(end->time_step_s, a->run.time_step_s);
  EXPECT_EQ(a->run.approach_steps_shared, 0);
  EXPECT_GT(end->state.world.step, 0);
  EXPECT_LT(end->state.world.step, a->run.steps);

  SpecimenOptions high = low;
  high.approach_end = nullptr;
  high.consolidation.target_stress_pa = 60e3;
  auto fresh = ConsolidateSpecimen(sample.value(), high);
  high.approach_from = end;
  auto shared = ConsolidateSpecimen(sample.value(), high);
  ASSERT_TRUE(fresh.ok() && shared.ok());
  EXPECT_EQ(shared->run.approach_steps_shared, end->state.world.step);
  EXPECT_EQ(shared->run.steps, fresh->run.steps);
  EXPECT_EQ(shared->run.approach_time_s, fresh->run.approach_time_s);
  EXPECT_EQ(shared->state.void_ratio, fresh->state.void_ratio);
  EXPECT_EQ(shared->state.top_stress_pa, fresh->state.top_stress_pa);
  ASSERT_EQ(shared->bodies.size(), fresh->bodies.size());
  for (size_t i = 0; i < fresh->bodies.position.size(); ++i) {
    ASSERT_EQ(shared->bodies.position[i], fresh->bodies.position[i]) << "body " << i;
    ASSERT_EQ(shared->bodies.velocity[i], fresh->bodies.velocity[i]) << "body " << i;
  }
  EXPECT_LT(fresh->state.void_ratio, a->state.void_ratio);

  // Not taken: a target the approach had reached, or another time step.
  SpecimenOptions same = low;
  same.approach_end = nullptr;
  same.approach_from = end;
  auto again = ConsolidateSpecimen(sample.value(), same);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->run.approach_steps_shared, 0);
  EXPECT_EQ(again->state.void_ratio, a->state.void_ratio);
  SpecimenOptions other_step = high;
  other_step.rayleigh_fraction = 0.15;
  auto other = ConsolidateSpecimen(sample.value(), other_step);
  ASSERT_TRUE(other.ok());
  EXPECT_EQ(other->run.approach_steps_shared, 0);
}

TEST(Servo, HoldsAConstantTargetWithinTwoPercentOnceSettled) {
  const double target = 40e3;
  auto sp = MakeSpecimen(SmallSpecimen(250, 9e-3, 25e-3, target));
  ASSERT_TRUE(sp.ok()) << sp.status().message();
  // A fresh world from the specimen, the servo on the top wall, then a step of the target.
  Material m = sp->material;
  m.friction = 0.0;
  WorldSettings settings;
  settings.gravity = sp->gravity;
  settings.time_step = sp->run.time_step_s;
  settings.max_speed = 10.0;
  World world(MaterialTable({m}), sp->bodies, sp->members, sp->walls, settings);
  const double area = 9e-3 * 9e-3;
  for (double goal : {target, 1.25 * target}) {
    ServoOptions so;
    so.target_stress_pa = goal;
    WallServo servo(kSpecimenTop, area, so);
    double worst = 0.0;
    Stage stage("servo", 12000);
    AddDynamicsElements(stage);
    stage.Add(MakeServoElement(&servo));
    // Settling: 4000 steps (15 ms); then every step's wall stress is checked.
    stage.Add(MakePeriodic("check", 1, [&](World& w, std::int64_t step) {
      if (step > 4000) worst = std::max(worst, std::abs(servo.MeasuredStress(w) - goal) / goal);
      return Status::Ok();
    }));
    ASSERT_TRUE(stage.Run(world).ok());
    EXPECT_LT(worst, 0.02) << "target " << goal << " Pa";
  }
}

TEST(SpecimenFile, RoundTrip) {
  auto sp = MakeSpecimen(SmallSpecimen(150, 8e-3, 25e-3, 25e3));
  ASSERT_TRUE(sp.ok()) << sp.status().message();
  const std::string path =
      (std::filesystem::temp_directory_path() / "graindem_test_specimen.h5").string();
  ASSERT_TRUE(WriteSpecimenFile(path, sp.value()).ok());
  auto back = ReadSpecimenFile(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->bodies.position, sp->bodies.position);
  EXPECT_EQ(back->bodies.mass, sp->bodies.mass);
  EXPECT_EQ(back->members.radius, sp->members.radius);
  EXPECT_EQ(back->walls.size(), sp->walls.size());
  EXPECT_EQ(back->walls[kSpecimenTop].point, sp->walls[kSpecimenTop].point);
  EXPECT_EQ(back->state.void_ratio, sp->state.void_ratio);
  EXPECT_EQ(back->state.coordination.contacts, sp->state.coordination.contacts);
  EXPECT_EQ(back->state.contact_stress_pa, sp->state.contact_stress_pa);
  EXPECT_EQ(back->shape_names, sp->shape_names);
  EXPECT_EQ(back->seed, sp->seed);
  EXPECT_EQ(back->material.friction, 0.4);
  std::filesystem::remove(path);
  EXPECT_EQ(ReadSpecimenFile(path).status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace graindem
