// Checkpoints within a laboratory stage (consolidation, shear), for a service that must carry a
// long stage across a crash or a restart: the stage hands out its whole state (the World's and
// its own: servo, controller, counters, the results recorded so far) when asked, and continues
// from such a state bit for bit. The engine decides nothing about when or where: the caller
// answers `due` (a wall clock, a flag) and stores what `save` is given.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "engine/core/status.h"
#include "engine/physics/world.h"

namespace graindem {

template <class State>
struct StageCheckpoints {
  // Asked every poll_steps steps of the stage, on the engine thread (keep it cheap); when it
  // answers true, the state after that step is handed to `save`. An error from `save` ends the
  // stage with it. Both empty → no checkpoints.
  std::function<bool()> due;
  std::function<Status(const State&)> save;
  std::int64_t poll_steps = 100;
  // A state handed to `save` before by the same stage of the same input and options: the
  // stage goes on from it (the step after it) instead of from its start. Null → from the start.
  std::shared_ptr<const State> resume;

  bool enabled() const { return due && save; }
};

// Puts a checkpoint's World state into `world` for the stage `stage` of `steps` steps: DATA_LOSS
// naming the stage when the state's step is outside [0, steps) or the state does not fit the
// world (`what`: "specimen", "sample").
inline Status ContinueWorldFrom(World& world, const WorldState& state, std::int64_t steps,
                                const std::string& stage, const std::string& what) {
  if (state.step < 0 || state.step >= steps) {
    return Status(StatusCode::kDataLoss, stage + ": the checkpoint's step " +
                                             std::to_string(state.step) +
                                             " is outside this stage's [0, " +
                                             std::to_string(steps) + ")");
  }
  if (Status st = world.ImportState(state); !st.ok()) {
    return Status(StatusCode::kDataLoss,
                  stage + ": the checkpoint does not fit this " + what + ": " + st.message());
  }
  return Status::Ok();
}

}  // namespace graindem
