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

}  // namespace
}  // namespace graindem::client
