#include "engine/scenes/stage.h"

namespace graindem {
namespace {

class InitialIntegrate final : public StepElement {
 public:
  const char* name() const override { return "initial_integrate"; }
  Status Run(World& world, std::int64_t) override {
    world.InitialIntegrate();
    return Status::Ok();
  }
};

class UpdateNeighbors final : public StepElement {
 public:
  const char* name() const override { return "neighbors"; }
  Status Run(World& world, std::int64_t) override {
    world.UpdateNeighbors();
    return Status::Ok();
  }
};

class ComputeForces final : public StepElement {
 public:
  const char* name() const override { return "forces"; }
  Status Run(World& world, std::int64_t) override {
    world.ComputeForces();
    return Status::Ok();
  }
};

class FinalIntegrate final : public StepElement {
 public:
  const char* name() const override { return "final_integrate"; }
  Status Run(World& world, std::int64_t) override { return world.FinalIntegrate(); }
};

class Periodic final : public StepElement {
 public:
  Periodic(const char* name, std::int64_t interval, std::function<Status(World&, std::int64_t)> fn,
           StepCount count)
      : name_(name), interval_(interval), fn_(std::move(fn)), count_(count) {}
  const char* name() const override { return name_; }
  Status Run(World& world, std::int64_t stage_step) override {
    const std::int64_t step = count_ == StepCount::kWorld ? world.step_count() : stage_step;
    if (interval_ <= 0 || step % interval_ != 0) return Status::Ok();
    return fn_(world, step);
  }

 private:
  const char* name_;
  std::int64_t interval_;
  std::function<Status(World&, std::int64_t)> fn_;
  StepCount count_;
};

}  // namespace

Stage& Stage::Add(std::unique_ptr<StepElement> element) {
  elements_.push_back(std::move(element));
  return *this;
}

Status Stage::Run(World& world) {
  steps_run_ = first_step_;
  stopped_by_.clear();
  stop_reason_.clear();
  for (auto& e : elements_) {
    e->stop_requested_ = false;
    e->stop_reason_.clear();
    if (Status s = e->Setup(world); !s.ok()) return s;
  }
  for (std::int64_t step = first_step_ + 1; step <= steps_ && stopped_by_.empty(); ++step) {
    for (auto& e : elements_) {
      if (Status s = e->Run(world, step); !s.ok()) return s;
    }
    steps_run_ = step;
    for (auto& e : elements_) {
      if (e->stop_requested_) {
        stopped_by_ = e->name();
        stop_reason_ = e->stop_reason_;
        break;
      }
    }
  }
  for (auto& e : elements_) {
    if (Status s = e->Teardown(world); !s.ok()) return s;
  }
  return Status::Ok();
}

std::vector<std::string> Stage::element_names() const {
  std::vector<std::string> names;
  for (const auto& e : elements_) names.emplace_back(e->name());
  return names;
}

void AddDynamicsElements(Stage& stage) {
  stage.Add(std::make_unique<InitialIntegrate>());
  stage.Add(std::make_unique<UpdateNeighbors>());
  stage.Add(std::make_unique<ComputeForces>());
  stage.Add(std::make_unique<FinalIntegrate>());
}

std::unique_ptr<StepElement> MakePeriodic(const char* name, std::int64_t interval,
                                          std::function<Status(World&, std::int64_t)> fn,
                                          StepCount count) {
  return std::make_unique<Periodic>(name, interval, std::move(fn), count);
}

std::unique_ptr<StepElement> MakeCancellationCheck(const std::atomic<bool>* flag,
                                                   std::int64_t interval) {
  return MakePeriodic("cancellation", interval, [flag](World& world, std::int64_t) {
    if (flag != nullptr && flag->load(std::memory_order_relaxed)) {
      return Status(StatusCode::kCancelled,
                    "cancelled at step " + std::to_string(world.step_count()));
    }
    return Status::Ok();
  });
}

}  // namespace graindem
