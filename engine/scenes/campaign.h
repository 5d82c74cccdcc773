// A direct shear campaign (paper §5.1, Fig. 10): specimens of one loose sample consolidated to
// several normal stresses, each sheared; peak and residual shear stress per test and the
// Mohr–Coulomb line through them (friction angle, cohesion intercept, R²) for peak and residual.
//
// The walls close once: the approach of a consolidation (walls closing at constant speed until
// the stress reaches the target) is the same for every target up to that point, so the tests
// are taken in the order of their stress and each goes on from the end of the approach of the
// test below it (SpecimenOptions::approach_from). Each specimen is bit for bit the one
// consolidated from its start; SpecimenRun::approach_steps_shared says how many of its steps
// were taken over.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/analysis/mohr_coulomb.h"
#include "engine/core/status.h"
#include "engine/scenes/direct_shear.h"
#include "engine/scenes/specimen.h"

namespace graindem {

struct CampaignOptions {
  SpecimenOptions specimen;  // consolidation.target_stress_pa is set per test
  DirectShearOptions shear;  // normal_stress_pa is set per test
  std::vector<double> normal_stresses_pa = {25e3, 50e3, 75e3, 100e3};
  MohrCoulombIntercept intercept = MohrCoulombIntercept::kFree;
  // Tests run at once (1 → one after another). Each runs on its own thread with
  // max(1, OpenMP threads / concurrent_tests) engine threads, so two tests at once on two cores
  // use both without the fork/join of a shared step; the first test's approach, which every
  // other test waits for, runs on all threads. The results are the same as one after
  // another (each test is deterministic for its thread count; docs/engine.md, "Determinism").
  // The specimen's and shear test's own progress callbacks are then called from the test
  // threads; `progress` below is serialised.
  int concurrent_tests = 1;
  // Called after each specimen and each test with a one-line account (serialised).
  std::function<void(const std::string&)> progress;
};

struct CampaignTest {
  double normal_stress_pa = 0.0;
  SpecimenState specimen;
  SpecimenRun specimen_run;
  ShearResult shear;
};

struct CampaignResult {
  std::vector<CampaignTest> tests;
  MohrCoulombFit peak_fit;
  MohrCoulombFit residual_fit;
  Index bodies = 0;
  double wall_seconds = 0.0;
};

StatusOr<CampaignResult> RunCampaign(const CampaignOptions& options);

// RunCampaign's parts, for a runner that keeps each test (or stage) across a restart: the
// options' check, test k's specimen and shear options (its stress set), the test made of its
// specimen and shear result, and the Mohr–Coulomb fits over result->tests.
Status ValidateCampaignOptions(const CampaignOptions& options);
SpecimenOptions CampaignSpecimenOptions(const CampaignOptions& options, size_t test);
DirectShearOptions CampaignShearOptions(const CampaignOptions& options, size_t test);
CampaignTest MakeCampaignTest(double normal_stress_pa, const Specimen& specimen, ShearResult shear);
Status FitCampaign(const CampaignOptions& options, CampaignResult* result);

}  // namespace graindem
