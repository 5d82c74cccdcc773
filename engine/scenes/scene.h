// A generic scene: the engine-side description of what `graindem run --local scene.json` runs.
// Plain values only; the job layer fills it from the protobuf message graindem.v1.Scene.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/geometry/vec.h"
#include "engine/physics/material.h"
#include "engine/physics/time_step.h"
#include "engine/physics/walls.h"
#include "engine/physics/world.h"

namespace graindem {

struct SphereSpec {
  Vec3 position = Vec3::Zero();          // [m]
  Vec3 velocity = Vec3::Zero();          // [m/s]
  Vec3 angular_velocity = Vec3::Zero();  // [rad/s]
  double radius = 0.0;                   // [m]
  double density = 0.0;                  // [kg/m³]
  Index material = 0;
};

// A rigid clump type: member spheres in the principal body frame (origin at the centre of mass),
// with the mass, volume and principal moments of inertia of the shape it represents (from the
// shape template; never summed over overlapping members).
struct ClumpType {
  std::string name;
  std::vector<Vec3> member_offsets;  // [m]
  std::vector<double> member_radii;  // [m]
  double mass = 0.0;                 // [kg]
  double volume = 0.0;               // [m³]
  Vec3 principal_inertia = Vec3::Zero();  // [kg m²]
};

struct ClumpSpec {
  Index type = 0;
  Vec3 position = Vec3::Zero();          // centre of mass [m]
  Vec3 velocity = Vec3::Zero();          // [m/s]
  Vec3 angular_velocity = Vec3::Zero();  // world frame [rad/s]
  Quat orientation = Quat::Identity();   // body → world
  Index material = 0;
};

struct OutputSpec {
  double timeseries_interval = 0.0;  // [s]; 0 → every 1/1000 of the duration
  double trajectory_interval = 0.0;  // [s]; 0 → first and last state only
  bool contacts = true;              // contact lists with every trajectory frame
};

struct SceneDescription {
  std::vector<Material> materials;
  std::vector<SphereSpec> spheres;  // bodies 0 .. S−1
  std::vector<ClumpType> clump_types;
  std::vector<ClumpSpec> clumps;    // bodies S .. S+C−1
  std::vector<Wall> walls;
  Vec3 gravity = Vec3::Zero();  // [m/s²]
  double time_step = 0.0;       // [s]; 0 → rayleigh_fraction × smallest Rayleigh time
  double rayleigh_fraction = 0.0;  // 0 → kDefaultRayleighFraction
  bool force_time_step = false;    // accept a step above the rule's limit (0.3 t_R, 0.3 t_crit)
  // kAuto (default): the contact rule when some body has more than one member (docs/engine.md),
  // the Rayleigh rule otherwise (plain spheres bit for bit as under kRayleigh).
  TimeStepRule time_step_rule = TimeStepRule::kAuto;
  double contact_fraction = 0.0;   // contact rule: 0 → kDefaultContactFraction
  double duration = 0.0;           // [s]
  OutputSpec output;
  bool limit_force = false;
  bool rolling_resistance = false;
  double neighbor_skin = 0.0;  // [m]; 0 → 0.5 × smallest radius
  double max_speed = 0.0;      // [m/s]; 0 → automatic (see ChooseSpeedLimit)
};

// Checks every field; the message names the field and the allowed range.
Status ValidateScene(const SceneDescription& scene);
// The step to use (physics/time_step.h: the one rule of every World), or an error if a given
// step exceeds the stable limit without force.
StatusOr<TimeStepChoice> ChooseTimeStep(const SceneDescription& scene);
// Speed above which the run is declared blown up: 10 × the largest speed the scene can
// produce from its initial velocities, wall motion and a free fall across its extent.
double ChooseSpeedLimit(const SceneDescription& scene);
// A world ready to run (validated scene).
StatusOr<World> BuildWorld(const SceneDescription& scene);

}  // namespace graindem
