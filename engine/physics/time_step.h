// Time-step rules. The Rayleigh time of a sphere, t_R = π r √(ρ/G) / (0.1631ν + 0.8766) with
// G = Y/(2(1+ν)) (Li, Xu & Thornton 2005; the LIGGGHTS/EDEM convention), bounds the step of an
// explicit DEM integration; the step is chosen as a fraction of the smallest t_R in the scene.
//
// The contact rule (rigid clumps, docs/engine.md "The contact rule for clumps") bounds the step
// by the stiffest contact the scene can produce instead: Hertz tangent stiffness at the largest
// overlap against the effective mass at the contact point, rotation included.
//
// ChooseTimeStep is the one place every World's step is chosen (scenes, specimens, direct
// shear); the choice it returns says which sphere or contact limits it and is recorded in the
// result files.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/physics/bodies.h"
#include "engine/physics/material.h"

namespace graindem {

// Default fraction of the Rayleigh time used when no step is given.
inline constexpr double kDefaultRayleighFraction = 0.1;
// Largest fraction accepted without an explicit override ("force"). Above ~0.3 t_R contacts
// at impact speeds of order 10 m/s are resolved by too few steps (docs/engine.md).
inline constexpr double kMaxRayleighFraction = 0.3;

inline double RayleighTime(double radius, double density, double youngs_modulus,
                           double poisson_ratio) {
  const double shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson_ratio + 0.8766);
}

// Duration of an elastic Hertz impact at relative normal speed v (Johnson 1985):
// t_c = 2.868 (m*² / (R* E*² v))^(1/5).
inline double HertzContactTime(double m_eff, double r_eff, double y_eff, double speed) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * y_eff * y_eff * speed), 0.2);
}

// Default fraction of the contact's critical step t_crit (contact rule): ≥ 20 steps per Hertz
// contact at the largest impact speed, as 0.1 t_R gives a 10 m/s sphere impact.
inline constexpr double kDefaultContactFraction = 0.1;
// Largest fraction of t_crit accepted for a given step without "force".
inline constexpr double kMaxContactFraction = 0.3;
// Floor of the impact speed the contact rule assumes (a scene at rest without gravity) [m/s].
inline constexpr double kMinImpactSpeed = 0.1;
// Force of the strongest contact under a confining stress σ: kStressForceFactor σ (2 r_b)²,
// r_b the body's bounding radius (about 5× the mean contact force of a dense packing).
inline constexpr double kStressForceFactor = 10.0;

// Which rule chooses the step. kAuto: the contact rule when any body has more than one member
// sphere (a rigid clump), the Rayleigh rule otherwise (plain spheres keep it bit for bit).
enum class TimeStepRule { kRayleigh, kContact, kAuto };
const char* TimeStepRuleName(TimeStepRule rule);  // "rayleigh", "contact", "auto"
// Parses "rayleigh" | "contact" | "auto"; INVALID_ARGUMENT naming `field` otherwise.
StatusOr<TimeStepRule> ParseTimeStepRule(const std::string& name, const std::string& field);

// One member sphere as the Rayleigh rule sees it.
struct RayleighSphere {
  double radius = 0.0;          // [m]
  double density = 0.0;         // of its body [kg/m³]
  double youngs_modulus = 0.0;  // [Pa]
  double poisson_ratio = 0.0;
  Index body = -1;
  Index member = -1;
};

// One rigid body (or several identical ones) as the contact rule sees it: mass, principal
// inertia and its members in the principal body frame.
struct ContactStepBody {
  double mass = 0.0;            // [kg]
  Vec3 inertia = Vec3::Zero();  // principal moments [kg m²]
  std::vector<Vec3> offsets;    // member centres in the body frame [m]
  std::vector<double> radii;    // [m]
  Index material = 0;
  Index body = -1;          // first body of this kind
  Index first_member = -1;  // its first member sphere
  Index count = 1;          // bodies of this kind in the world
};

// What the scene can do to a contact (contact rule): the largest relative normal speed of an
// impact and the largest confining stress; the overlap bound is the larger of the two Hertz
// overlaps (docs/engine.md).
struct ContactLoad {
  double impact_speed = 0.0;          // [m/s]; floored at kMinImpactSpeed
  double stress = 0.0;                // [Pa]; 0: no confining stress
  std::vector<Index> wall_materials;  // materials of the walls members can touch; empty: none
};

// What a stage asks for: a given step, or a fraction of the smallest Rayleigh time (Rayleigh
// rule) or of the stiffest contact's critical step (contact rule).
struct TimeStepRequest {
  double time_step = 0.0;          // [s]; > 0: this step
  double rayleigh_fraction = 0.0;  // used when time_step is 0; 0 → kDefaultRayleighFraction
  double fallback_step = 0.0;      // [s]; the step of a world without spheres
  TimeStepRule rule = TimeStepRule::kRayleigh;
  double contact_fraction = 0.0;  // contact rule; 0 → kDefaultContactFraction
  ContactLoad load;               // contact rule
};

// The stiffest contact the contact rule found.
struct LimitingContact {
  bool wall = false;  // member against a wall; else two members of different bodies
  Index body_a = -1, member_a = -1;
  Index body_b = -1, member_b = -1;  // −1 for a wall
  double r_eff = 0.0;                // R* [m]
  double m_eff = 0.0;      // effective mass of the stiffest mode at the contact point [kg]
  double m_body = 0.0;     // m* of the bodies, translation only [kg]
  double overlap = 0.0;    // largest overlap δ [m]
  double stiffness = 0.0;  // Hertz tangent stiffness Sn = 2Y*√(R*δ) [N/m]
  double omega = 0.0;      // [rad/s]
  double damping_ratio = 0.0;
  double critical_step = 0.0;  // t_crit = (2/ω)(√(1+ζ²) − ζ) [s]
  double travel_step = 0.0;    // r_min / (4 v_impact) [s]
};

// The step a World runs with, and why.
struct TimeStepChoice {
  double time_step = 0.0;      // [s]
  double rayleigh_time = 0.0;  // smallest in the world [s]; +∞ without spheres
  double fraction = 0.0;       // time_step / rayleigh_time (0 without spheres)
  bool given = false;          // the step was given, not derived
  // The sphere of the smallest Rayleigh time (−1 without spheres) and its radius [m].
  Index limiting_body = -1;
  Index limiting_member = -1;
  double limiting_radius = 0.0;
  TimeStepRule rule = TimeStepRule::kRayleigh;  // the rule applied (never kAuto)
  // Contact rule: the contact that limits it and the load assumed; fraction is then
  // time_step / contact.critical_step.
  LimitingContact contact;
  ContactLoad load;

  // One line for run files, result files and job status, e.g. "1.60e-07 s = 0.1 t_R; t_R =
  // 1.60e-06 s of member 12 (body 12, r = 0.50 mm): Rayleigh rule".
  std::string Describe() const;
};

// The step for these spheres (the smallest Rayleigh time over all of them, first in order on
// ties). The caller checks a given step against its own limit. The Rayleigh rule only; a
// request for another rule is answered with the Rayleigh rule.
TimeStepChoice ChooseTimeStep(const std::vector<RayleighSphere>& spheres,
                              const TimeStepRequest& request);

// The step under request.rule: the Rayleigh rule as above, or the contact rule over `bodies`
// (materials: the world's table). kAuto picks the contact rule when a body has > 1 member.
TimeStepChoice ChooseTimeStep(const std::vector<RayleighSphere>& spheres,
                              const std::vector<ContactStepBody>& bodies,
                              const MaterialTable& materials, const TimeStepRequest& request);

// The stiffest contact over `bodies` (the contact rule's analysis, docs/engine.md).
LimitingContact StiffestContact(const std::vector<ContactStepBody>& bodies,
                                const MaterialTable& materials, const ContactLoad& load);

// One ContactStepBody per body of a world (count 1 each).
std::vector<ContactStepBody> ContactStepBodiesOf(const Bodies& bodies,
                                                 const MemberSpheres& members);
// True when some body has more than one member sphere.
bool HasClumps(const std::vector<ContactStepBody>& bodies);

// Every member sphere of these bodies, with each body's density mass/volume, or `density` when
// it is > 0 (lab stages: the specimen's grain density), and the elastic constants of the
// member's material.
std::vector<RayleighSphere> RayleighSpheresOf(const Bodies& bodies, const MemberSpheres& members,
                                              const MaterialTable& materials, double density = 0.0);

}  // namespace graindem
