#include "engine/physics/stability_guards.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace graindem {

double StepGuards::SpeedLimitSquared() const {
  const double travel_speed = max_step_travel / time_step;
  const double limit = max_speed > 0.0 ? std::min(max_speed, travel_speed) : travel_speed;
  return limit * limit;
}

Status ReportBlowUp(const Bodies& bodies, const StepGuards& guards, StepClock clock) {
  const double limit = guards.max_speed;
  const double dt = guards.time_step;
  for (Index b = 0; b < bodies.size(); ++b) {
    const double speed = bodies.velocity[b].norm();
    const bool finite = std::isfinite(speed) && bodies.position[b].allFinite() &&
                        bodies.angular_velocity[b].allFinite();
    const bool too_far = finite && speed * dt > guards.max_step_travel;
    if (finite && !too_far && (limit <= 0.0 || speed <= limit)) continue;
    std::ostringstream os;
    os << "numerical blow-up at step " << clock.step << " (t = " << clock.time << " s): body " << b;
    if (!finite) {
      os << " has a non-finite position or velocity";
    } else if (too_far && (limit <= 0.0 || speed <= limit)) {
      os << " moves " << speed * dt << " m per step at " << speed
         << " m/s, more than half the smallest sphere radius (" << guards.max_step_travel
         << " m): contacts would be missed between two force computations";
    } else {
      os << " reached speed " << speed << " m/s, above the limit " << limit << " m/s";
    }
    os << "; reduce the time step (now " << dt << " s) or check for overlapping initial positions";
    return {StatusCode::kFailedPrecondition, os.str()};
  }
  return Internal("blow-up flagged but no offending body found");
}

Status ReportDeepOverlap(const OverlapView& view, const NeighborList& neighbors,
                         const std::vector<Wall>& walls, const WallContacts& wall_contacts,
                         StepClock clock) {
  const Vec3* x = view.position;
  const double* rad = view.radius;
  const double* limit = view.overlap_limit;
  std::ostringstream os;
  os << "contact not resolved at step " << clock.step << " (t = " << clock.time << " s): ";
  bool found = false;
  for (Index k = 0; k < neighbors.pair_count() && !found; ++k) {
    const Index i = neighbors.first()[k], j = neighbors.partner()[k];
    const double overlap = rad[i] + rad[j] - (x[i] - x[j]).norm();
    const double lim = std::min(limit[i], limit[j]);
    if (!(overlap < lim)) {
      os << "spheres " << i << " and " << j << " (bodies " << view.body[i] << " and "
         << view.body[j] << ") overlap by " << overlap << " m, at least the smaller radius " << lim
         << " m";
      found = true;
    }
  }
  const Index* cand_start = wall_contacts.candidate_start();
  const Index* cand = wall_contacts.candidates();
  for (Index s = 0; s < view.spheres && !found; ++s) {
    for (Index c = cand_start[s]; c < cand_start[s + 1] && !found; ++c) {
      const Wall& wall = walls[static_cast<size_t>(cand[c])];
      const auto touch = TouchWall(wall, x[s], rad[s]);
      if (!touch || rad[s] - touch->distance < limit[s]) continue;
      os << "sphere " << s << " (body " << view.body[s] << ") overlaps wall '" << wall.name
         << "' by " << rad[s] - touch->distance << " m, at least its radius " << limit[s] << " m";
      found = true;
    }
  }
  if (!found) os << "a contact overlapped by at least the smaller radius";
  os << ". The Hertz contact law needs overlaps much smaller than the radii: the impact is too "
        "fast for the material's stiffness (raise youngs_modulus_pa or lower the speeds) or the "
        "initial positions overlap";
  return {StatusCode::kFailedPrecondition, os.str()};
}

Status CheckWallSpeeds(const std::vector<Wall>& walls, const StepGuards& guards, StepClock clock) {
  const double travel_speed = guards.max_step_travel / guards.time_step;
  for (const Wall& wall : walls) {
    if (!(wall.velocity.norm() <= travel_speed)) {
      std::ostringstream os;
      os << "wall '" << wall.name << "' moves " << wall.velocity.norm() * guards.time_step
         << " m per step at step " << clock.step << ", more than half the smallest sphere radius ("
         << guards.max_step_travel
         << " m): spheres could pass through it between two force computations; lower its "
            "speed or the time step";
      return {StatusCode::kFailedPrecondition, os.str()};
    }
  }
  return Status::Ok();
}

}  // namespace graindem
