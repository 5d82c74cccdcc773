#include "server/jobs/progress_to_proto.h"

#include <string_view>

namespace graindem::jobs {

void ToProgressProto(const SceneJobProgress& p, v1::Progress* out) {
  out->set_stage("scene");
  out->set_step(p.step);
  out->set_total_steps(p.total_steps);
  out->set_simulated_time_s(p.time);
  out->set_duration_s(p.duration);
  out->set_fraction(p.total_steps > 0
                        ? static_cast<double>(p.step) / static_cast<double>(p.total_steps)
                        : 1.0);
  out->set_eta_s(p.eta_seconds);
  out->set_kinetic_energy_j(p.kinetic_energy);
  out->set_steps_per_second(p.steps_per_second);
}

void ToProgressProto(const LabJobProgress& p, v1::Progress* out) {
  out->set_stage(p.stage);
  out->set_step(p.figures.step);
  out->set_simulated_time_s(p.figures.time_s);
  out->set_fraction(p.fraction);
  out->set_eta_s(p.eta_s);
  out->set_steps_per_second(p.member_steps_per_second);
  out->set_test_index(p.test_index);
  out->set_test_count(p.test_count);
  out->set_shear_ratio(p.figures.shear_ratio);
  out->set_shear_stress_pa(p.figures.shear_stress_pa);
  out->set_normal_stress_pa(p.figures.normal_stress_pa);
  out->set_void_ratio(p.figures.void_ratio);
  out->set_total_steps(p.figures.stage_steps_estimate);
  out->set_target_stress_pa(p.figures.target_stress_pa);
  out->set_phase(p.figures.phase);
  out->set_height_m(p.figures.height_m);
  out->set_expected_height_m(p.figures.expected_height_m);
  if (std::string_view(p.figures.phase) == "servo") {
    const LabEquilibrium& q = p.figures.equilibrium;
    v1::EquilibriumProgress* e = out->mutable_equilibrium();
    e->set_checks(q.checks);
    e->set_checks_passed(q.checks_passed);
    e->set_checks_required(q.checks_required);
    e->set_stress_pa(q.stress_pa);
    e->set_stress_tolerance(q.stress_tolerance);
    e->set_unbalanced_force_ratio(q.unbalanced_force_ratio);
    e->set_max_unbalanced_force_ratio(q.max_unbalanced_force_ratio);
    e->set_kinetic_energy_ratio(q.kinetic_energy_ratio);
    e->set_max_kinetic_energy_ratio(q.max_kinetic_energy_ratio);
  }
  out->set_job_step(p.job_step);
  out->set_job_total_steps(p.job_total_steps);
  out->set_time_steps_per_second(p.time_steps_per_second);
}

}  // namespace graindem::jobs
