// Live progress of the laboratory stages (consolidation, shear), for the service's Watch
// stream and the CLI. Called from inside a stage every `progress_interval_steps` steps on the
// engine thread: keep the callback short (the service throttles it by wall-clock time).
#pragma once

#include <cstdint>
#include <functional>

#include "engine/physics/world.h"

namespace graindem {

// Consolidation's servo phase against the equilibrium criterion (specimen.h): the figures of
// the latest check and their limits.
struct LabEquilibrium {
  int checks = 0;         // checks made so far
  int checks_passed = 0;  // consecutive passing checks up to the latest
  int checks_required = 0;
  double stress_pa = 0.0;  // top-wall stress averaged over the last check interval
  double stress_tolerance = 0.0;
  double unbalanced_force_ratio = 0.0;
  double max_unbalanced_force_ratio = 0.0;
  double kinetic_energy_ratio = 0.0;
  double max_kinetic_energy_ratio = 0.0;
};

struct LabProgress {
  const char* stage = "";  // "consolidation" or "shear"
  const char* phase = "";  // consolidation: "approach" or "servo"
  std::int64_t step = 0;   // of the stage's world
  // Steps the stage is expected to take in all: the shear stage's planned count (exact), or
  // for consolidation the steps run plus an estimate of those left (the approach: the gap to
  // expected_height_m at the wall speed; the servo: what the equilibrium checks still need).
  std::int64_t stage_steps_estimate = 0;
  double time_step_s = 0.0;
  double time_s = 0.0;            // simulated time of the stage's world
  double fraction = 0.0;          // of this stage, [0, 1]; an estimate for consolidation
  double target_stress_pa = 0.0;  // consolidation target, or the test's normal stress
  double normal_stress_pa = 0.0;  // top wall, latest
  double shear_ratio = 0.0;       // shear only
  double shear_stress_pa = 0.0;   // shear only, latest sample
  double void_ratio = 0.0;
  // Consolidation only.
  double height_m = 0.0;           // between the bottom and top walls
  double expected_height_m = 0.0;  // where the approach is expected to end (an estimate)
  double mean_diameter_m = 0.0;    // number mean of the volume-equivalent diameters
  LabEquilibrium equilibrium;      // servo phase
};

using LabProgressFn = std::function<void(const World&, const LabProgress&)>;

}  // namespace graindem
