#include "server/jobs/result_to_proto.h"

namespace graindem::jobs {

void ToResultProto(const RunSummary& s, v1::ResultInfo* out) {
  out->set_steps(s.steps);
  out->set_simulated_time_s(s.simulated_time);
  out->set_kinetic_energy_final_j(s.kinetic_energy_final);
  out->set_compute_time_s(s.wall_seconds);
  out->set_bodies(s.bodies);
  out->set_walls(s.walls);
  out->set_time_step_rule(s.time_step_rule);
}

void ToResultProto(const LabJobSummary& s, v1::ResultInfo* out) {
  out->set_steps(s.steps);
  out->set_simulated_time_s(s.simulated_time_s);
  out->set_compute_time_s(s.wall_seconds);
  out->set_bodies(s.bodies);
  out->set_walls(s.walls);
  out->set_void_ratio(s.void_ratio);
  out->set_peak_friction_angle_deg(s.peak_friction_angle_deg);
  out->set_residual_friction_angle_deg(s.residual_friction_angle_deg);
  out->set_time_step_rule(s.time_step_rule);
}

void ToResultProto(const TemplateJobSummary& s, const std::vector<std::string>& names,
                   v1::ResultInfo* out) {
  out->set_compute_time_s(s.wall_seconds);
  out->set_steps(static_cast<std::int64_t>(s.templates.size()));
  for (const std::string& name : names) out->add_template_names(name);
}

}  // namespace graindem::jobs
