// Servo control of a wall's normal stress (the paper's "servo control" of the vertical stress
// during consolidation and shear, §4; the law is the one of Itasca PFC's wall servo).
//
// Law: every step the wall's velocity along its inward normal n is
//   v_n = clamp( α · A (σ_target − σ) / (k_w Δt), −v_max, +v_max ),
// with σ = −F_wall·n / A the measured stress, A the loaded area, Δt the time step and k_w the
// wall's contact stiffness: the sum over the member spheres touching the wall of the Hertz
// tangent stiffness dF/dδ = 2 Y* √(R δ) (= Sn of docs/engine.md). If the particles responded as
// springs fixed behind the wall, one step would remove the fraction α of the stress error; the
// specimen behind the contacts is softer (springs in series), so the true correction per step
// is smaller than α and the loop is stable for α < 1. α and v_max are named options. With no
// contact (k_w = 0) the wall approaches at v_max. The wall's velocity components along the
// plane (e.g. the shear motion of a box half) are left as they are.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "engine/core/status.h"
#include "engine/physics/world.h"
#include "engine/scenes/stage.h"

namespace graindem {

struct ServoOptions {
  double target_stress_pa = 50e3;
  double gain_fraction = 0.05;   // α in (0, 1]
  double max_speed_m_s = 0.05;   // v_max > 0
  std::int64_t stiffness_interval_steps = 10;  // k_w is re-evaluated this often (≥ 1)
};

// Field names prefixed by `where` (e.g. "consolidation.servo").
Status ValidateServoOptions(const ServoOptions& options, const std::string& where);

// What a servo carries from one step to the next (checkpoint / restart): the contact
// stiffness it last evaluated (re-evaluated every stiffness_interval_steps) and its last
// measurement and command.
struct ServoState {
  double stiffness = 0.0;      // [N/m]
  double last_stress = 0.0;    // [Pa]
  double last_velocity = 0.0;  // [m/s]
};

class WallServo {
 public:
  WallServo(Index wall, double area_m2, const ServoOptions& options);

  // Measures the stress of the last force computation and sets the wall's normal velocity.
  void Control(World& world, std::int64_t step);
  // Stops the wall's motion along its normal.
  void Halt(World& world) const;

  double MeasuredStress(const World& world) const;
  // Σ 2 Y* √(R δ) over the member spheres touching the wall [N/m].
  double ContactStiffness(const World& world) const;

  Index wall() const { return wall_; }
  double area() const { return area_; }
  double target() const { return options_.target_stress_pa; }
  double last_stress() const { return last_stress_; }
  double last_normal_velocity() const { return last_velocity_; }
  double stiffness() const { return stiffness_; }
  ServoState state() const { return {stiffness_, last_stress_, last_velocity_}; }
  void Restore(const ServoState& s) {
    stiffness_ = s.stiffness;
    last_stress_ = s.last_stress;
    last_velocity_ = s.last_velocity;
  }

 private:
  Index wall_;
  double area_;
  ServoOptions options_;
  double stiffness_ = 0.0;
  double last_stress_ = 0.0;
  double last_velocity_ = 0.0;
};

// A step element that calls servo->Control every step (the servo outlives the stage).
std::unique_ptr<StepElement> MakeServoElement(WallServo* servo);

}  // namespace graindem
