// `graindem submit` for the laboratory jobs without writing JSON: --shear-test, --specimen or
// --campaign with flags for the common fields (everything else takes the paper's defaults,
// proto/graindem/v1/jobs.proto); or a job spec file (graindem.v1.JobSpec JSON, e.g.
// {"shear_test": {"specimen": {...}, "shear": {...}}}). Also the lines the CLI prints for
// laboratory jobs (progress figures, friction angles).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "graindem/v1/jobs.pb.h"

namespace graindem::client {

struct LabFlags {
  bool shear_test = false, specimen = false, campaign = false;
  std::string specimen_job;              // --specimen-job: shear a stored specimen
  int particles = 0;                     // 0 → default mass
  std::vector<std::string> templates;    // --template (repeatable)
  std::vector<double> box_m;             // --box-m x,y,z
  double target_stress_pa = 0.0;
  double normal_stress_pa = 0.0;
  std::vector<double> normal_stresses_pa;
  double shear_velocity_m_s = 0.0;
  double max_shear_ratio = 0.0;
  double rayleigh_fraction = 0.0;
  // --accuracy fast|default|accurate: the preset for the specimen and the shear parts (sets the
  // time step and the shear velocity; not together with --rayleigh-fraction or
  // --shear-velocity). Empty → the knobs.
  std::string accuracy;
  std::uint64_t seed = 0;
  std::string size_basis;  // --size-basis mass|number; empty → the server default (by mass)

  bool any() const { return shear_test || specimen || campaign; }
};

void AddLabFlags(CLI::App* submit, LabFlags& flags);

// The job spec the flags describe. Returns false (with `error` naming the flag) when they do
// not make one.
bool LabSpecFromFlags(const LabFlags& flags, v1::JobSpec* spec, std::string* error);

// Reads `text` as a graindem.v1.JobSpec with a laboratory kind; false when it is not one (then
// the file is a scene).
bool ParseLabJobSpec(const std::string& text, v1::JobSpec* spec);

// The accuracy presets a lab spec asks for: "fast", "specimen default, shear fast", or empty
// when none is set.
std::string LabAccuracyText(const v1::JobSpec& spec);

// The figures of the current stage: "consolidation, walls closing: sigma_v 12.300 of 50.000
// kPa  height 31.20 mm (stops near 18.3 mm)  e 1.0123", then in the servo phase the
// equilibrium criteria against their limits ("… UFR 3.1e-03 (<= 1e-02)  Ek/Ec 2.0e-05
// (<= 1e-04)  checks passed 1/3 in a row …"), or "test 2/4 shear 7.30 %  tau 31.200 kPa
// sigma_n 50.100 of 50.000 kPa  e 0.6012"; then "  accuracy fast" when the job carries its
// spec and it sets a preset. The Python client prints the same (graindem.progress).
std::string LabProgressText(const v1::Job& job);
// "step 12300 of ~110000 (2450 steps/s)": the job's time steps; empty when not planned.
std::string LabStepsText(const v1::Progress& progress);
// "< 1 s", "42 s", "3 min 05 s", "1 h 02 min"; "unknown" for 0.
std::string DurationText(double seconds);
// The line `graindem watch` prints for a laboratory job: name, state, percent, the stage's
// figures, the steps and (while RUNNING) "ETA 3 min 05 s".
std::string LabJobLine(const v1::Job& job);
// "peak friction angle 41.2 deg, residual 36.9 deg, void ratio 0.652" (SUCCEEDED lab jobs),
// then "; accuracy fast" likewise.
std::string LabResultText(const v1::Job& job);

}  // namespace graindem::client
