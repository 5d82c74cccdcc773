// `graindem submit --accuracy`: the preset reaches the specimen and the shear parts of the spec,
// is refused together with the knobs it sets, and the status lines name it.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "client/lab_submit.h"

namespace graindem::client {
namespace {

bool Parse(std::vector<std::string> args, LabFlags& flags) {
  CLI::App app("graindem");
  CLI::App* submit = app.add_subcommand("submit");
  AddLabFlags(submit, flags);
  args.insert(args.begin(), "submit");
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::ParseError&) {
    return false;
  }
  return true;
}

TEST(LabSubmitAccuracy, ShearTestGetsThePresetInBothParts) {
  LabFlags f;
  ASSERT_TRUE(Parse({"--shear-test", "--accuracy", "fast", "--particles", "400"}, f));
  v1::JobSpec spec;
  std::string error;
  ASSERT_TRUE(LabSpecFromFlags(f, &spec, &error)) << error;
  EXPECT_EQ(spec.shear_test().specimen().accuracy(), v1::ACCURACY_FAST);
  EXPECT_EQ(spec.shear_test().shear().accuracy(), v1::ACCURACY_FAST);
  EXPECT_EQ(spec.shear_test().shear().rayleigh_fraction(), 0.0);
  EXPECT_EQ(spec.shear_test().shear().shear_velocity_m_s(), 0.0);
  EXPECT_EQ(LabAccuracyText(spec), "fast");
}

TEST(LabSubmitAccuracy, CampaignAndSpecimenGetThePreset) {
  LabFlags c;
  ASSERT_TRUE(Parse({"--campaign", "--accuracy", "accurate"}, c));
  v1::JobSpec spec;
  std::string error;
  ASSERT_TRUE(LabSpecFromFlags(c, &spec, &error)) << error;
  EXPECT_EQ(spec.campaign().specimen().accuracy(), v1::ACCURACY_ACCURATE);
  EXPECT_EQ(spec.campaign().shear().accuracy(), v1::ACCURACY_ACCURATE);
  LabFlags s;
  ASSERT_TRUE(Parse({"--specimen", "--accuracy", "default"}, s));
  v1::JobSpec specimen;
  ASSERT_TRUE(LabSpecFromFlags(s, &specimen, &error)) << error;
  EXPECT_EQ(specimen.specimen().accuracy(), v1::ACCURACY_DEFAULT);
  EXPECT_EQ(LabAccuracyText(specimen), "default");
}

TEST(LabSubmitAccuracy, UnknownNameAndKnobsItSetsAreRefused) {
  LabFlags bad;
  EXPECT_FALSE(Parse({"--shear-test", "--accuracy", "exact"}, bad));
  std::string error;
  v1::JobSpec spec;
  LabFlags step;
  ASSERT_TRUE(Parse({"--shear-test", "--accuracy", "fast", "--rayleigh-fraction", "0.1"}, step));
  EXPECT_FALSE(LabSpecFromFlags(step, &spec, &error));
  EXPECT_NE(error.find("--accuracy"), std::string::npos) << error;
  EXPECT_NE(error.find("--rayleigh-fraction"), std::string::npos) << error;
  LabFlags velocity;
  ASSERT_TRUE(Parse({"--shear-test", "--accuracy", "fast", "--shear-velocity", "0.01"}, velocity));
  EXPECT_FALSE(LabSpecFromFlags(velocity, &spec, &error));
  EXPECT_NE(error.find("--shear-velocity"), std::string::npos) << error;
  LabFlags programmatic;
  programmatic.shear_test = true;
  programmatic.accuracy = "exact";
  EXPECT_FALSE(LabSpecFromFlags(programmatic, &spec, &error));
  EXPECT_NE(error.find("fast, default, accurate"), std::string::npos) << error;
}

TEST(LabSubmitAccuracy, StatusLinesNameThePreset) {
  v1::Job job;
  job.set_kind(v1::JOB_KIND_SHEAR_TEST);
  job.mutable_result()->set_peak_friction_angle_deg(41.2);
  job.mutable_result()->set_residual_friction_angle_deg(36.9);
  job.mutable_progress()->set_stage("shear");
  EXPECT_EQ(LabResultText(job).find("accuracy"), std::string::npos);
  EXPECT_EQ(LabProgressText(job).find("accuracy"), std::string::npos);
  job.mutable_spec()->mutable_shear_test()->mutable_shear()->set_accuracy(v1::ACCURACY_FAST);
  const std::string result = LabResultText(job);
  EXPECT_EQ(result.substr(result.size() - std::string("; accuracy fast").size()), "; accuracy fast")
      << result;
  EXPECT_NE(LabProgressText(job).find("  accuracy fast"), std::string::npos);
  // Parts with different presets (possible in a JSON spec) are both named.
  job.mutable_spec()->mutable_shear_test()->mutable_specimen()->set_accuracy(v1::ACCURACY_ACCURATE);
  EXPECT_EQ(LabAccuracyText(job.spec()), "specimen accurate, shear fast");
}

// The progress lines, exactly; tests/python/test_progress.py holds the Python client to the
// same strings.
v1::Job ProgressJob() {
  v1::Job job;
  job.set_name("jobs/x");
  job.set_kind(v1::JOB_KIND_CAMPAIGN);
  job.set_state(v1::RUNNING);
  v1::Progress* p = job.mutable_progress();
  p->set_fraction(0.124);
  p->set_test_index(2);
  p->set_test_count(4);
  p->set_target_stress_pa(50e3);
  p->set_void_ratio(0.61234);
  p->set_job_step(61500);
  p->set_job_total_steps(497000);
  p->set_time_steps_per_second(610.4);
  p->set_eta_s(714.2);
  return job;
}

TEST(LabProgressLines, ApproachServoAndShearSayWhereTheJobIs) {
  v1::Job job = ProgressJob();
  v1::Progress* p = job.mutable_progress();
  p->set_stage("consolidation");
  p->set_phase("approach");
  p->set_normal_stress_pa(1234.5);
  p->set_height_m(0.0413);
  p->set_expected_height_m(0.01804);
  EXPECT_EQ(LabJobLine(job),
            "jobs/x RUNNING  12.4 %  test 2/4 consolidation, walls closing: sigma_v 1.234 of "
            "50.000 kPa  height 41.30 mm (stops near 18.0 mm)  e 0.6123  step 61500 of ~497000 "
            "(610 steps/s)  ETA 11 min 54 s");
  p->set_phase("servo");
  p->set_normal_stress_pa(48100.0);
  EXPECT_EQ(LabProgressText(job),
            "test 2/4 consolidation, servo to equilibrium: sigma_v 48.100 of 50.000 kPa  first "
            "equilibrium check pending  e 0.6123");
  v1::EquilibriumProgress* q = p->mutable_equilibrium();
  q->set_checks(2);
  q->set_checks_passed(1);
  q->set_checks_required(3);
  q->set_stress_pa(49612.0);
  q->set_stress_tolerance(0.01);
  q->set_unbalanced_force_ratio(4.23e-3);
  q->set_max_unbalanced_force_ratio(0.01);
  q->set_kinetic_energy_ratio(3.04e-5);
  q->set_max_kinetic_energy_ratio(1e-4);
  EXPECT_EQ(LabProgressText(job),
            "test 2/4 consolidation, servo to equilibrium: sigma_v 49.612 of 50.000 kPa (within "
            "1 %)  UFR 4.2e-03 (<= 1e-02)  Ek/Ec 3.0e-05 (<= 1e-04)  checks passed 1/3 in a row  "
            "e 0.6123");
  p->set_stage("shear");
  p->set_shear_ratio(0.0942);
  p->set_shear_stress_pa(31880.0);
  p->set_normal_stress_pa(50210.0);
  EXPECT_EQ(LabProgressText(job),
            "test 2/4 shear 9.42 %  tau 31.880 kPa  sigma_n 50.210 of 50.000 kPa  e 0.6123");
  job.set_state(v1::SUCCEEDED);  // no steps or time left once it has ended
  EXPECT_EQ(LabJobLine(job), "jobs/x SUCCEEDED  12.4 %  " + LabProgressText(job));
}

TEST(LabProgressLines, DurationsReadAsPeopleSayThem) {
  EXPECT_EQ(DurationText(0.0), "unknown");
  EXPECT_EQ(DurationText(0.3), "< 1 s");
  EXPECT_EQ(DurationText(41.6), "42 s");
  EXPECT_EQ(DurationText(185.0), "3 min 05 s");
  EXPECT_EQ(DurationText(3725.0), "1 h 02 min");
  EXPECT_EQ(LabStepsText(v1::Progress()), "");
}

}  // namespace
}  // namespace graindem::client
