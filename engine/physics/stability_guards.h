// The blow-up guards of a step: what FinalIntegrate checks and how the failure is reported, so
// that a run which no longer means anything stops with a message naming the step, the body or
// the contact, and the knob to turn — never written on as NaN.
//   - a body whose position or velocity is not finite, or whose speed exceeds the scene's limit;
//   - a body or wall that would move more than half the smallest member radius in one step
//     (contacts could be missed between two force computations);
//   - a contact overlapping by at least the smaller radius (the Hertz law assumes overlaps much
//     smaller than the radii).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/status.h"
#include "engine/physics/bodies.h"
#include "engine/physics/neighbor_list.h"
#include "engine/physics/wall_contacts.h"
#include "engine/physics/walls.h"

namespace graindem {

struct StepGuards {
  double max_speed = 0.0;        // [m/s]; 0 → no speed limit (non-finite values still caught)
  double max_step_travel = 0.0;  // half the smallest member radius [m]
  double time_step = 0.0;        // [s]

  // The one squared speed no body may exceed: the runaway limit or the step-travel limit.
  double SpeedLimitSquared() const;
};

struct StepClock {
  std::int64_t step = 0;
  double time = 0.0;  // [s]
};

// The first body that broke a limit, with its numbers.
Status ReportBlowUp(const Bodies& bodies, const StepGuards& guards, StepClock clock);

// The first contact that overlaps by at least its limit (pairs first, then walls).
struct OverlapView {
  const Vec3* position = nullptr;
  const double* radius = nullptr;
  const double* overlap_limit = nullptr;
  const Index* body = nullptr;
  Index spheres = 0;
};
Status ReportDeepOverlap(const OverlapView& view, const NeighborList& neighbors,
                         const std::vector<Wall>& walls, const WallContacts& wall_contacts,
                         StepClock clock);

// FAILED_PRECONDITION naming the first wall that moves more than max_step_travel in one step.
Status CheckWallSpeeds(const std::vector<Wall>& walls, const StepGuards& guards, StepClock clock);

}  // namespace graindem
