#include "client/lab_submit.h"

#include <google/protobuf/util/json_util.h>

#include <cstdio>

namespace graindem::client {

void AddLabFlags(CLI::App* s, LabFlags& f) {
  s->add_flag("--shear-test", f.shear_test,
              "submit a direct shear test (of a new specimen, or of --specimen-job)");
  s->add_flag("--specimen", f.specimen, "submit a specimen generation job");
  s->add_flag("--campaign", f.campaign,
              "submit a campaign: one sample sheared at each --normal-stresses");
  s->add_option("--specimen-job", f.specimen_job, "--shear-test of this SUCCEEDED specimen job");
  s->add_option("--particles", f.particles, "particle count (default: the paper's 18.29 g)")
      ->check(CLI::Range(1, 100000000));
  s->add_option("--template", f.templates,
                "particle shape templates/{id} (repeatable; default plain spheres); builtin: "
                "every clump template of the server's built-in library (the bundled NIST sand)");
  s->add_option("--box-m", f.box_m, "box x,y and initial height z [m] (default 0.025,0.025,0.06)")
      ->expected(3)->delimiter(',');
  s->add_option("--target-stress", f.target_stress_pa,
                "consolidation stress [Pa] (default 50e3; a campaign uses each normal stress)");
  s->add_option("--normal-stress", f.normal_stress_pa,
                "shear test normal stress [Pa] (default: the consolidation stress)");
  s->add_option("--normal-stresses", f.normal_stresses_pa,
                "campaign normal stresses [Pa] (default 25e3,50e3,75e3,100e3)")
      ->delimiter(',');
  s->add_option("--shear-velocity", f.shear_velocity_m_s, "shear velocity [m/s] (default 1e-3)");
  s->add_option("--max-shear-ratio", f.max_shear_ratio,
                "final shear displacement / box length (default 0.2)");
  s->add_option("--rayleigh-fraction", f.rayleigh_fraction,
                "time step / Rayleigh time (default 0.1)");
  s->add_option("--accuracy", f.accuracy,
                "accuracy preset of the specimen and the shear test: fast (0.2 t_R, inertial "
                "number <= 1e-3), default (0.1 t_R, I <= 3e-4) or accurate (0.05 t_R, I <= 1e-4); "
                "or campaign (0.1 t_R, I <= 1e-3: measured on the paper's whole campaign, "
                "docs/validation.md); sets the time step and the shear velocity "
                "(docs/performance.md)")
      ->check(CLI::IsMember({"fast", "default", "accurate", "campaign"}));
  s->add_option("--seed", f.seed, "random seed of the insertion (default 1)");
  s->add_option("--size-basis", f.size_basis,
                "sizes 1-2 mm uniform by mass (default; the paper's grain count, LIGGGHTS' mass "
                "fractions) or by number (docs/direct-shear.md)")
      ->check(CLI::IsMember({"mass", "number"}));
}

namespace {

v1::Accuracy AccuracyFromName(const std::string& name) {
  if (name == "fast") return v1::ACCURACY_FAST;
  if (name == "default") return v1::ACCURACY_DEFAULT;
  if (name == "accurate") return v1::ACCURACY_ACCURATE;
  if (name == "campaign") return v1::ACCURACY_CAMPAIGN;
  return v1::ACCURACY_UNSPECIFIED;
}

std::string AccuracyName(v1::Accuracy a) {
  switch (a) {
    case v1::ACCURACY_FAST: return "fast";
    case v1::ACCURACY_DEFAULT: return "default";
    case v1::ACCURACY_ACCURATE: return "accurate";
    case v1::ACCURACY_CAMPAIGN: return "campaign";
    default: return "";
  }
}

}  // namespace

bool LabSpecFromFlags(const LabFlags& f, v1::JobSpec* spec, std::string* error) {
  if (static_cast<int>(f.shear_test) + static_cast<int>(f.specimen) +
          static_cast<int>(f.campaign) != 1) {
    *error = "choose one of --shear-test, --specimen, --campaign";
    return false;
  }
  const v1::Accuracy accuracy = AccuracyFromName(f.accuracy);
  if (!f.accuracy.empty() && accuracy == v1::ACCURACY_UNSPECIFIED) {
    *error = "--accuracy " + f.accuracy + ": not one of fast, default, accurate, campaign";
    return false;
  }
  if (accuracy != v1::ACCURACY_UNSPECIFIED && f.rayleigh_fraction != 0.0) {
    *error = "--accuracy sets the time step: give either --accuracy or --rayleigh-fraction, "
             "not both";
    return false;
  }
  if (accuracy != v1::ACCURACY_UNSPECIFIED && f.shear_velocity_m_s != 0.0) {
    *error = "--accuracy sets the shear velocity: give either --accuracy or --shear-velocity, "
             "not both";
    return false;
  }
  v1::SpecimenSpec sp;
  sp.set_accuracy(accuracy);
  if (f.particles > 0) sp.set_particle_count(f.particles);
  for (const std::string& t : f.templates) {
    sp.add_template_names(t.rfind("templates/", 0) == 0 ? t : "templates/" + t);
  }
  if (f.box_m.size() == 3) {
    sp.mutable_box_size_m()->set_x(f.box_m[0]);
    sp.mutable_box_size_m()->set_y(f.box_m[1]);
    sp.mutable_box_size_m()->set_z(f.box_m[2]);
  }
  sp.set_target_stress_pa(f.target_stress_pa);
  sp.set_rayleigh_fraction(f.rayleigh_fraction);
  sp.set_seed(f.seed);
  if (f.size_basis == "number") sp.set_size_basis(v1::SIZE_BASIS_BY_NUMBER);
  if (f.size_basis == "mass") sp.set_size_basis(v1::SIZE_BASIS_BY_MASS);
  v1::ShearOptions sh;
  sh.set_normal_stress_pa(f.normal_stress_pa);
  sh.set_shear_velocity_m_s(f.shear_velocity_m_s);
  sh.set_max_shear_ratio(f.max_shear_ratio);
  sh.set_rayleigh_fraction(f.rayleigh_fraction);
  sh.set_accuracy(accuracy);
  if (f.specimen) {
    *spec->mutable_specimen() = sp;
  } else if (f.shear_test) {
    v1::ShearTestSpec* st = spec->mutable_shear_test();
    if (!f.specimen_job.empty()) {
      st->set_specimen_job(f.specimen_job.rfind("jobs/", 0) == 0 ? f.specimen_job
                                                                 : "jobs/" + f.specimen_job);
    } else {
      *st->mutable_specimen() = sp;
    }
    *st->mutable_shear() = sh;
  } else {
    v1::CampaignSpec* c = spec->mutable_campaign();
    *c->mutable_specimen() = sp;
    for (double s : f.normal_stresses_pa) c->add_normal_stresses_pa(s);
    sh.clear_normal_stress_pa();
    if (f.normal_stress_pa != 0.0) {
      *error = "--normal-stress: a campaign takes --normal-stresses";
      return false;
    }
    *c->mutable_shear() = sh;
  }
  return true;
}

bool ParseLabJobSpec(const std::string& text, v1::JobSpec* spec) {
  google::protobuf::util::JsonParseOptions o;
  o.ignore_unknown_fields = false;
  if (!google::protobuf::util::JsonStringToMessage(text, spec, o).ok()) return false;
  return spec->has_specimen() || spec->has_shear_test() || spec->has_campaign();
}

std::string LabAccuracyText(const v1::JobSpec& spec) {
  v1::Accuracy specimen = v1::ACCURACY_UNSPECIFIED, shear = v1::ACCURACY_UNSPECIFIED;
  if (spec.has_specimen()) {
    specimen = spec.specimen().accuracy();
  } else if (spec.has_shear_test()) {
    if (spec.shear_test().has_specimen()) specimen = spec.shear_test().specimen().accuracy();
    shear = spec.shear_test().shear().accuracy();
  } else if (spec.has_campaign()) {
    specimen = spec.campaign().specimen().accuracy();
    shear = spec.campaign().shear().accuracy();
  }
  const std::string a = AccuracyName(specimen), b = AccuracyName(shear);
  if (a.empty() || b.empty() || a == b) return a.empty() ? b : a;
  return "specimen " + a + ", shear " + b;
}

std::string LabProgressText(const v1::Job& j) {
  const v1::Progress& p = j.progress();
  char b[400] = "";
  const std::string test = p.test_count() > 0 ? "test " + std::to_string(p.test_index()) + "/" +
                                                    std::to_string(p.test_count()) + " "
                                              : "";
  char target[64] = "";
  if (p.target_stress_pa() > 0.0) {
    std::snprintf(target, sizeof target, " of %.3f", p.target_stress_pa() / 1e3);
  }
  if (p.stage() == "shear") {
    std::snprintf(b, sizeof b, "%sshear %.2f %%  tau %.3f kPa  sigma_n %.3f%s kPa  e %.4f",
                  test.c_str(), 100.0 * p.shear_ratio(), p.shear_stress_pa() / 1e3,
                  p.normal_stress_pa() / 1e3, target, p.void_ratio());
  } else if (p.stage() == "consolidation" && p.phase() == "servo" &&
             p.equilibrium().checks() == 0) {
    std::snprintf(b, sizeof b,
                  "%sconsolidation, servo to equilibrium: sigma_v %.3f%s kPa  first equilibrium "
                  "check pending  e %.4f",
                  test.c_str(), p.normal_stress_pa() / 1e3, target, p.void_ratio());
  } else if (p.stage() == "consolidation" && p.phase() == "servo") {
    const v1::EquilibriumProgress& q = p.equilibrium();
    std::snprintf(b, sizeof b,
                  "%sconsolidation, servo to equilibrium: sigma_v %.3f%s kPa (within %g %%)  "
                  "UFR %.1e (<= %.0e)  Ek/Ec %.1e (<= %.0e)  checks passed %d/%d in a row  "
                  "e %.4f",
                  test.c_str(), q.stress_pa() / 1e3, target, 100.0 * q.stress_tolerance(),
                  q.unbalanced_force_ratio(), q.max_unbalanced_force_ratio(),
                  q.kinetic_energy_ratio(), q.max_kinetic_energy_ratio(), q.checks_passed(),
                  q.checks_required(), p.void_ratio());
  } else if (p.stage() == "consolidation") {
    char expect[64] = "";
    if (p.expected_height_m() > 0.0) {
      std::snprintf(expect, sizeof expect, " (stops near %.1f mm)", 1e3 * p.expected_height_m());
    }
    std::snprintf(b, sizeof b,
                  "%sconsolidation, walls closing: sigma_v %.3f%s kPa  height %.2f mm%s  e %.4f",
                  test.c_str(), p.normal_stress_pa() / 1e3, target, 1e3 * p.height_m(), expect,
                  p.void_ratio());
  } else {
    std::snprintf(b, sizeof b, "%s%s", test.c_str(), p.stage().c_str());
  }
  const std::string accuracy = LabAccuracyText(j.spec());
  return accuracy.empty() ? std::string(b) : std::string(b) + "  accuracy " + accuracy;
}

std::string LabStepsText(const v1::Progress& p) {
  if (p.job_total_steps() <= 0) return "";
  char b[120];
  char rate[48] = "";
  if (p.time_steps_per_second() > 0.0) {
    std::snprintf(rate, sizeof rate, " (%.0f steps/s)", p.time_steps_per_second());
  }
  std::snprintf(b, sizeof b, "step %lld of ~%lld%s", static_cast<long long>(p.job_step()),
                static_cast<long long>(p.job_total_steps()), rate);
  return b;
}

std::string DurationText(double seconds) {
  if (!(seconds > 0.0)) return "unknown";
  const long long s = static_cast<long long>(seconds + 0.5);
  char b[48];
  if (s < 1) {
    return "< 1 s";
  } else if (s < 60) {
    std::snprintf(b, sizeof b, "%lld s", s);
  } else if (s < 3600) {
    std::snprintf(b, sizeof b, "%lld min %02lld s", s / 60, s % 60);
  } else {
    std::snprintf(b, sizeof b, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  }
  return b;
}

std::string LabJobLine(const v1::Job& j) {
  const v1::Progress& p = j.progress();
  char head[160];
  std::snprintf(head, sizeof head, "%s %s %5.1f %%  ", j.name().c_str(),
                v1::JobState_Name(j.state()).c_str(), 100.0 * p.fraction());
  std::string line = head + LabProgressText(j);
  if (j.state() != v1::RUNNING) return line;
  const std::string steps = LabStepsText(p);
  if (!steps.empty()) line += "  " + steps;
  return line + "  ETA " + DurationText(p.eta_s());
}

std::string LabResultText(const v1::Job& j) {
  const v1::ResultInfo& r = j.result();
  char b[240];
  if (j.kind() == v1::JOB_KIND_SPECIMEN) {
    std::snprintf(b, sizeof b, "void ratio %.4f (%d bodies)", r.void_ratio(), r.bodies());
  } else {
    std::snprintf(b, sizeof b,
                  "peak friction angle %.2f deg, residual %.2f deg%s; void ratio %.4f "
                  "(%d bodies)",
                  r.peak_friction_angle_deg(), r.residual_friction_angle_deg(),
                  j.kind() == v1::JOB_KIND_CAMPAIGN ? " (Mohr-Coulomb fits)"
                                                    : " (atan tau/sigma_n)",
                  r.void_ratio(), r.bodies());
  }
  const std::string accuracy = LabAccuracyText(j.spec());
  return accuracy.empty() ? std::string(b) : std::string(b) + "; accuracy " + accuracy;
}

}  // namespace graindem::client
