// Clump scenes for the contact time-step rule (docs/engine.md, "The contact rule for clumps"),
// shared by tests/stability/test_clump_time_step.cc and bench/accuracy_clump_time_step.cc:
// impacts of a clump with a small eccentric and a small central member against a wall and
// against a second clump, and a closed box of clumps (an elastic clump gas). Every scene is a
// SceneDescription, so the step comes from ChooseTimeStep(scene) exactly as for a job.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "engine/scenes/scene.h"
#include "tests/stability/stability_scenes.h"

namespace graindem::stability {

// A clump of five members in a body of ellipsoidal mass (semi-axes 1.25, 0.85, 0.85 mm,
// ρ = kDensity): a 0.8 mm central member, two 0.5 mm members at x = ±0.7 mm, and two bumps of
// 0.1 mm (0.08 of the ~1.2 mm equivalent radius, as the smallest OMCM members of real grains):
// A at (1.1, 0, −0.75) mm, the lowest point of the clump, 1.1 mm off the centre of mass (an
// impact on A spins the clump), and B at (0, 0, 0.85) mm, on the axis through the centre.
inline ClumpType BumpClump() {
  ClumpType t;
  t.name = "bump";
  t.member_offsets = {Vec3(0, 0, 0), Vec3(0.7e-3, 0, 0), Vec3(-0.7e-3, 0, 0),
                      Vec3(1.1e-3, 0, -0.75e-3), Vec3(0, 0, 0.85e-3)};
  t.member_radii = {0.8e-3, 0.5e-3, 0.5e-3, 0.1e-3, 0.1e-3};
  const double a = 1.25e-3, b = 0.85e-3, c = 0.85e-3;
  t.volume = 4.0 / 3.0 * std::numbers::pi * a * b * c;
  t.mass = kDensity * t.volume;
  t.principal_inertia = Vec3(t.mass * (b * b + c * c) / 5, t.mass * (a * a + c * c) / 5,
                             t.mass * (a * a + b * b) / 5);
  return t;
}
inline constexpr Index kEccentricBump = 3, kCentralBump = 4;

enum class StepRule { kRayleigh, kContact, kGiven };

struct ClumpImpactOptions {
  bool wall = true;       // clump on a floor; else two clumps head on
  bool eccentric = true;  // on bump A (lever 1.1 mm); else on bump B (central)
  double speed = 1.0;     // relative normal approach speed [m/s]
  Material material = Stiff(0.9, 0.0);
  StepRule rule = StepRule::kContact;
  double fraction = 0.0;   // of t_R or t_crit; 0: the rule's default
  double time_step = 0.0;  // kGiven [s]
};

struct ClumpImpactResult {
  Status status = Status::Ok();
  double time_step = 0.0;          // [s]
  double restitution = 0.0;        // −(contact-normal relative speed after)/(before)
  double kinetic_ratio = 0.0;      // kinetic energy after / before
  double max_overlap_ratio = 0.0;  // largest overlap / bump radius
  int contact_steps = 0;
  TimeStepChoice choice;
};

inline Quat Flipped() { return Quat(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX())); }

// Scene of one impact. The bump that hits is the lowest point of the upper (or only) clump; the
// lower clump is the mirror image. Initial gap 1 µm.
inline SceneDescription ClumpImpactScene(const ClumpImpactOptions& o) {
  SceneDescription s;
  s.materials = {o.material};
  s.clump_types = {BumpClump()};
  const double gap = 1e-6;
  const double reach = o.eccentric ? 0.85e-3 : 0.95e-3;          // centre to the bump's far side
  const Quat down = o.eccentric ? Quat::Identity() : Flipped();  // bump facing −z
  const Quat up = o.eccentric ? Flipped() : Quat::Identity();    // bump facing +z
  ClumpSpec upper;
  upper.orientation = down;
  if (o.wall) {
    upper.position = Vec3(0, 0, reach + gap);
    upper.velocity = Vec3(0, 0, -o.speed);
    s.clumps = {upper};
    s.walls = {Plane(Vec3::Zero(), Vec3::UnitZ(), "floor")};
  } else {
    upper.position = Vec3(0, 0, reach + gap / 2);
    upper.velocity = Vec3(0, 0, -o.speed / 2);
    ClumpSpec lower;
    lower.orientation = up;
    lower.position = Vec3(0, 0, -reach - gap / 2);
    lower.velocity = Vec3(0, 0, o.speed / 2);
    s.clumps = {upper, lower};
  }
  s.duration = 1.0;
  s.output.contacts = false;
  s.max_speed = 10.0 * o.speed + 1.0;
  if (o.rule == StepRule::kGiven) {
    s.time_step = o.time_step;
    s.force_time_step = true;
    s.time_step_rule = TimeStepRule::kContact;
  } else if (o.rule == StepRule::kContact) {
    s.time_step_rule = TimeStepRule::kContact;
    s.contact_fraction = o.fraction;
  } else {
    s.time_step_rule = TimeStepRule::kRayleigh;
    s.rayleigh_fraction = o.fraction;
  }
  return s;
}

// Velocity of the body point at world position p.
inline Vec3 PointVelocity(const World& w, Index b, const Vec3& p) {
  return w.bodies().velocity[b] + w.bodies().angular_velocity[b].cross(p - w.bodies().position[b]);
}

// World position of member m's point farthest along −n.
inline Vec3 MemberTip(const World& w, Index b, Index m, const Vec3& n) {
  const Index k = w.bodies().first_member[b] + m;
  const Vec3 centre = w.bodies().position[b] + w.bodies().orientation[b] * w.members().offset[k];
  return centre - w.members().radius[k] * n;
}

inline double KineticEnergy(const World& w) {
  return w.TranslationalKineticEnergy() + w.RotationalKineticEnergy();
}

// The scene's World and the step it chose (the rule's report), or the reason there is none.
inline StatusOr<World> BuildSceneWorld(const SceneDescription& scene, TimeStepChoice* choice) {
  StatusOr<TimeStepChoice> chosen = ChooseTimeStep(scene);
  if (!chosen.ok()) return chosen.status();
  *choice = *chosen;
  return BuildWorld(scene);
}

// Runs the impact until the first contact has ended; measures the normal restitution at the
// contact point (the relative velocity of the two contacting surface points along the normal).
inline ClumpImpactResult RunClumpImpact(const ClumpImpactOptions& o) {
  ClumpImpactResult r;
  const SceneDescription scene = ClumpImpactScene(o);
  StatusOr<World> built = BuildSceneWorld(scene, &r.choice);
  if (!built.ok()) {
    r.status = built.status();
    return r;
  }
  r.time_step = r.choice.time_step;
  World& w = *built;
  const Index bump = o.eccentric ? kEccentricBump : kCentralBump;
  const Vec3 n = Vec3::UnitZ();  // contact normal, from the lower surface to the upper
  auto normal_speed = [&] {
    const Vec3 p = MemberTip(w, 0, bump, n);
    Vec3 v = PointVelocity(w, 0, p);
    if (!o.wall) v -= PointVelocity(w, 1, p);
    return v.dot(n);
  };
  const double before = normal_speed();
  const double e0 = KineticEnergy(w);
  bool touched = false;
  const std::int64_t limit = 50'000'000;
  for (std::int64_t i = 0; i < limit; ++i) {
    if (Status st = w.Step(); !st.ok()) {
      r.status = st;
      return r;
    }
    const std::vector<ContactRecord> contacts = w.Contacts();
    if (!contacts.empty()) {
      touched = true;
      ++r.contact_steps;
      for (const ContactRecord& c : contacts) {
        r.max_overlap_ratio = std::max(r.max_overlap_ratio, c.overlap / 0.1e-3);
      }
    } else if (touched) {
      break;
    }
  }
  r.restitution = -normal_speed() / before;
  r.kinetic_ratio = KineticEnergy(w) / e0;
  return r;
}

// ---- an elastic clump gas --------------------------------------------------------------------

struct ClumpGasOptions {
  int per_side = 3;         // per_side³ clumps on a lattice
  double spacing = 3.2e-3;  // [m]
  double speed = 1.0;       // RMS of each velocity component [m/s]
  Material material = Stiff(1.0, 0.0);
  StepRule rule = StepRule::kContact;
  double fraction = 0.0;
  double time_step = 0.0;  // kGiven
  std::uint32_t seed = 5;
};

inline SceneDescription ClumpGasScene(const ClumpGasOptions& o) {
  SceneDescription s;
  s.materials = {o.material};
  s.clump_types = {BumpClump()};
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double size = o.per_side * o.spacing;
  for (int i = 0; i < o.per_side; ++i) {
    for (int j = 0; j < o.per_side; ++j) {
      for (int k = 0; k < o.per_side; ++k) {
        ClumpSpec c;
        c.position = o.spacing * Vec3(i + 0.5, j + 0.5, k + 0.5);
        c.velocity = o.speed * Vec3(n01(rng), n01(rng), n01(rng));
        c.angular_velocity = o.speed / 1e-3 * Vec3(n01(rng), n01(rng), n01(rng));
        c.orientation = Quat(n01(rng), n01(rng), n01(rng), n01(rng)).normalized();
        s.clumps.push_back(c);
      }
    }
  }
  s.walls = ClosedBox(size);
  s.duration = 1.0;
  s.output.contacts = false;
  s.max_speed = 50.0 * o.speed;
  if (o.rule == StepRule::kGiven) {
    s.time_step = o.time_step;
    s.force_time_step = true;
    s.time_step_rule = TimeStepRule::kContact;
  } else if (o.rule == StepRule::kContact) {
    s.time_step_rule = TimeStepRule::kContact;
    s.contact_fraction = o.fraction;
  } else {
    s.time_step_rule = TimeStepRule::kRayleigh;
    s.rayleigh_fraction = o.fraction;
  }
  return s;
}

struct ClumpGasResult {
  Status status = Status::Ok();
  double time_step = 0.0;
  double worst_energy_error = 0.0;  // max |E/E0 − 1| over the samples
  double final_energy_error = 0.0;
  std::int64_t steps_run = 0;
  std::int64_t contact_samples = 0;
  TimeStepChoice choice;
};

// Runs `steps` steps (the step of the scene's rule, or `time_step` when given) and samples the
// total energy every `sample` steps.
inline ClumpGasResult RunClumpGas(const ClumpGasOptions& o, std::int64_t steps,
                                  std::int64_t sample = 10) {
  ClumpGasResult r;
  const SceneDescription scene = ClumpGasScene(o);
  StatusOr<World> built = BuildSceneWorld(scene, &r.choice);
  if (!built.ok()) {
    r.status = built.status();
    return r;
  }
  r.time_step = r.choice.time_step;
  World& w = *built;
  const double e0 = TotalEnergy(w);
  for (std::int64_t s = 0; s < steps; ++s) {
    if (Status st = w.Step(); !st.ok()) {
      r.status = st;
      r.steps_run = s;
      return r;
    }
    if (s % sample == 0) {
      const double err = std::abs(TotalEnergy(w) / e0 - 1.0);
      if (!std::isfinite(err)) {
        r.status = FailedPrecondition("energy not finite");
        return r;
      }
      r.worst_energy_error = std::max(r.worst_energy_error, err);
      r.contact_samples += w.Contacts().empty() ? 0 : 1;
    }
  }
  r.steps_run = steps;
  r.final_energy_error = std::abs(TotalEnergy(w) / e0 - 1.0);
  return r;
}

}  // namespace graindem::stability
