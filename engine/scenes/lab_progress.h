// Live progress of the laboratory stages (consolidation, shear), for the service's Watch
// stream and the CLI. Called from inside a stage every `progress_interval_steps` steps on the
// engine thread: keep the callback short (the service throttles it by wall-clock time).
#pragma once

#include <cstdint>
#include <functional>

#include "engine/physics/world.h"

namespace graindem {

struct LabProgress {
  const char* stage = "";         // "consolidation" or "shear"
  std::int64_t step = 0;          // of the stage's world
  double time_s = 0.0;            // simulated time of the stage's world
  double fraction = 0.0;          // of this stage, [0, 1]; an estimate for consolidation
  double target_stress_pa = 0.0;  // consolidation target, or the test's normal stress
  double normal_stress_pa = 0.0;  // top wall, latest
  double shear_ratio = 0.0;       // shear only
  double shear_stress_pa = 0.0;   // shear only, latest sample
  double void_ratio = 0.0;
};

using LabProgressFn = std::function<void(const World&, const LabProgress&)>;

}  // namespace graindem
