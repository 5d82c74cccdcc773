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

class StepElement {
 public:
  virtual ~StepElement() = default;
  virtual const char* name() const = 0;
  virtual Status Setup(World& /*world*/) { return Status::Ok(); }
  // `step` counts from 1 within the stage.
  virtual Status Run(World& world, std::int64_t step) = 0;
  virtual Status Teardown(World& /*world*/) { return Status::Ok(); }
};

class Stage {
 public:
  Stage(std::string name, std::int64_t steps) : name_(std::move(name)), steps_(steps) {}
  Stage& Add(std::unique_ptr<StepElement> element);
  // Setup of every element, `steps` steps of the list, teardown. Stops at the first error.
  Status Run(World& world);
  const std::string& name() const { return name_; }
  std::int64_t steps() const { return steps_; }
  std::vector<std::string> element_names() const;

 private:
  std::string name_;
  std::int64_t steps_;
  std::vector<std::unique_ptr<StepElement>> elements_;
};

// The velocity-Verlet step as four elements (see engine/physics/world.h).
void AddDynamicsElements(Stage& stage);
// Calls `fn(world, step)` every `interval` steps (and never when interval ≤ 0).
std::unique_ptr<StepElement> MakePeriodic(const char* name, std::int64_t interval,
                                          std::function<Status(World&, std::int64_t)> fn);
// Stops the stage with CANCELLED once `*flag` is set (checked every `interval` steps).
std::unique_ptr<StepElement> MakeCancellationCheck(const std::atomic<bool>* flag,
                                                   std::int64_t interval);

}  // namespace graindem
