// What a scene run reports and records. The run loop itself is the job runner
// (server/jobs/scene_job_runner.h), shared by `graindem run --local`, `graindem demo` and
// graindemd.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/status.h"
#include "engine/scenes/scene.h"

namespace graindem {

struct RunSummary {
  Index bodies = 0;
  Index walls = 0;
  std::int64_t steps = 0;
  double time_step = 0.0;       // [s]
  double rayleigh_time = 0.0;   // [s]
  double rayleigh_fraction = 0.0;
  double simulated_time = 0.0;  // [s]
  double kinetic_energy_initial = 0.0;  // [J]
  double kinetic_energy_final = 0.0;    // [J]
  double wall_seconds = 0.0;
  double sphere_steps_per_second = 0.0;  // member spheres × steps / wall time
  std::int64_t neighbor_rebuilds = 0;
  std::string kernel;
  std::string time_step_rule;  // TimeStepChoice::Describe(): the step and what limits it
};

}  // namespace graindem
