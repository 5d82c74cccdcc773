#include "engine/scenes/servo.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/analysis/stress.h"
#include "engine/core/number_text.h"

namespace graindem {
namespace {

class ServoElement final : public StepElement {
 public:
  explicit ServoElement(WallServo* servo) : servo_(servo) {}
  const char* name() const override { return "servo"; }
  Status Run(World& world, std::int64_t step) override {
    servo_->Control(world, step);
    return Status::Ok();
  }

 private:
  WallServo* servo_;
};

}  // namespace

Status ValidateServoOptions(const ServoOptions& o, const std::string& where) {
  if (!(o.target_stress_pa > 0.0) || !std::isfinite(o.target_stress_pa)) {
    return InvalidArgument(where + ".target_stress_pa = " + NumberText(o.target_stress_pa) +
                           " is outside the allowed range (0, inf) Pa");
  }
  if (!(o.gain_fraction > 0.0 && o.gain_fraction <= 1.0)) {
    return InvalidArgument(where + ".gain_fraction = " + NumberText(o.gain_fraction) +
                           " is outside the allowed range (0, 1]");
  }
  if (!(o.max_speed_m_s > 0.0) || !std::isfinite(o.max_speed_m_s)) {
    return InvalidArgument(where + ".max_speed_m_s = " + NumberText(o.max_speed_m_s) +
                           " is outside the allowed range (0, inf) m/s");
  }
  if (o.stiffness_interval_steps < 1) {
    return InvalidArgument(where + ".stiffness_interval_steps = " +
                           std::to_string(o.stiffness_interval_steps) +
                           " is outside the allowed range [1, inf)");
  }
  return Status::Ok();
}

WallServo::WallServo(Index wall, double area_m2, const ServoOptions& options)
    : wall_(wall), area_(area_m2), options_(options) {}

double WallServo::MeasuredStress(const World& world) const {
  return WallNormalStress(world, wall_, area_);
}

double WallServo::ContactStiffness(const World& world) const {
  const Wall& w = world.walls()[static_cast<size_t>(wall_)];
  const auto& members = world.members();
  const auto& bodies = world.bodies();
  double k = 0.0;
  for (Index s = 0; s < members.size(); ++s) {
    const size_t si = static_cast<size_t>(s);
    const Index b = members.body[si];
    const Vec3 centre = bodies.position[static_cast<size_t>(b)] +
                        bodies.orientation[static_cast<size_t>(b)] * members.offset[si];
    const double r = members.radius[si];
    const auto touch = TouchWall(w, centre, r);
    if (!touch) continue;
    const double overlap = r - touch->distance;
    if (overlap <= 0.0) continue;
    const double y_eff = world.materials().pair(members.material[si], w.material).y_eff;
    k += 2.0 * y_eff * std::sqrt(r * overlap);
  }
  return k;
}

void WallServo::Control(World& world, std::int64_t step) {
  if (step == 1 || step % options_.stiffness_interval_steps == 0) {
    stiffness_ = ContactStiffness(world);
  }
  last_stress_ = MeasuredStress(world);
  double v = options_.max_speed_m_s;
  if (stiffness_ > 0.0) {
    v = options_.gain_fraction * area_ * (options_.target_stress_pa - last_stress_) /
        (stiffness_ * world.time_step());
    v = std::clamp(v, -options_.max_speed_m_s, options_.max_speed_m_s);
  }
  last_velocity_ = v;
  Wall& w = world.walls()[static_cast<size_t>(wall_)];
  w.velocity += (v - w.velocity.dot(w.normal)) * w.normal;
}

void WallServo::Halt(World& world) const {
  Wall& w = world.walls()[static_cast<size_t>(wall_)];
  w.velocity -= w.velocity.dot(w.normal) * w.normal;
}

std::unique_ptr<StepElement> MakeServoElement(WallServo* servo) {
  return std::make_unique<ServoElement>(servo);
}

}  // namespace graindem
