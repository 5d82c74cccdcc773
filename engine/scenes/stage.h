// A stage (settle, compaction, servo equilibrium, shear, or a generic scene run) is a fixed,
// ordered list of step elements, each run once per step, in the spirit of GROMACS' modular
// simulator: the hot loop holds no if-flags; what a stage needs is decided when it is built.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/physics/world.h"

namespace graindem {

// An element ends its stage early (a control element whose goal is reached: equilibrium, the
// final shear ratio) by calling StopStage() and returning Ok; errors are only for failures.
// The step in which the stop is asked completes (every element runs for it), then Teardown runs
// and Stage::Run returns Ok with stopped_early() set.
class StepElement {
 public:
  virtual ~StepElement() = default;
  virtual const char* name() const = 0;
  virtual Status Setup(World& /*world*/) { return Status::Ok(); }
  // `step` counts from 1 within the stage.
  virtual Status Run(World& world, std::int64_t step) = 0;
  virtual Status Teardown(World& /*world*/) { return Status::Ok(); }

  bool stop_requested() const { return stop_requested_; }
  const std::string& stop_reason() const { return stop_reason_; }

 protected:
  void StopStage(std::string reason) {
    stop_requested_ = true;
    stop_reason_ = std::move(reason);
  }

 private:
  friend class Stage;
  bool stop_requested_ = false;
  std::string stop_reason_;
};

class Stage {
 public:
  Stage(std::string name, std::int64_t steps) : name_(std::move(name)), steps_(steps) {}
  Stage& Add(std::unique_ptr<StepElement> element);
  // Setup of every element, up to `steps` steps of the list, teardown. Returns the first
  // error; an element's StopStage() ends the stage after the current step with Ok.
  Status Run(World& world);
  // A stage continued from a checkpoint taken after its step `step` (from a World whose state
  // was saved then): Run goes on with step + 1, so that every element sees the step numbers of
  // an uninterrupted run. 0 (the default): from the start.
  void set_first_step(std::int64_t step) { first_step_ = step; }
  const std::string& name() const { return name_; }
  std::int64_t steps() const { return steps_; }
  std::vector<std::string> element_names() const;
  // After Run: steps run, whether an element stopped the stage, which one and why.
  std::int64_t steps_run() const { return steps_run_; }
  bool stopped_early() const { return !stopped_by_.empty(); }
  const std::string& stopped_by() const { return stopped_by_; }
  const std::string& stop_reason() const { return stop_reason_; }

 private:
  std::string name_;
  std::int64_t steps_;
  std::int64_t first_step_ = 0;
  std::int64_t steps_run_ = 0;
  std::string stopped_by_;
  std::string stop_reason_;
  std::vector<std::unique_ptr<StepElement>> elements_;
};

// The velocity-Verlet step as four elements (see engine/physics/world.h).
void AddDynamicsElements(Stage& stage);
// Which steps a periodic element counts: the stage's (0 at its start) or the World's, so that a
// stage resumed from a checkpoint at any step keeps its records on the same steps as an
// uninterrupted run.
enum class StepCount { kStage, kWorld };
// Calls `fn(world, step)` whenever `step` — the stage's or the World's step count — is a
// multiple of `interval` (and never when interval ≤ 0).
std::unique_ptr<StepElement> MakePeriodic(const char* name, std::int64_t interval,
                                          std::function<Status(World&, std::int64_t)> fn,
                                          StepCount count = StepCount::kStage);
// Stops the stage with CANCELLED once `*flag` is set (checked every `interval` steps).
std::unique_ptr<StepElement> MakeCancellationCheck(const std::atomic<bool>* flag,
                                                   std::int64_t interval);

}  // namespace graindem
