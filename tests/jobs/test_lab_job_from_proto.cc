// Laboratory job specs → engine options for the accuracy presets: every preset sets its knobs
// in the specimen and shear parts (shear test and campaign), a preset together with a knob it
// sets is refused naming both, an unknown preset is refused with the allowed names; and a small
// real shear test asked for ACCURACY_FAST runs at the velocity of its inertial-number ceiling
// and records it in its result file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "engine/io/h5.h"
#include "engine/scenes/accuracy_presets.h"
#include "server/jobs/lab_job_from_proto.h"
#include "server/jobs/lab_job_runner.h"

namespace graindem::jobs {
namespace {

const TemplateLookup kNoTemplates;

struct PresetCase {
  v1::Accuracy accuracy;
  const AccuracyPreset* preset;
};

class Preset : public ::testing::TestWithParam<PresetCase> {};

TEST_P(Preset, SetsTheSpecimenTimeStep) {
  v1::SpecimenSpec spec;
  spec.set_accuracy(GetParam().accuracy);
  auto o = SpecimenOptionsFromProto(spec, "spec.specimen", kNoTemplates);
  ASSERT_TRUE(o.ok()) << o.status().message();
  EXPECT_DOUBLE_EQ(o->rayleigh_fraction, GetParam().preset->rayleigh_fraction);
  // The same fraction of the contact rule's critical time for clumps.
  EXPECT_DOUBLE_EQ(o->contact_fraction, GetParam().preset->rayleigh_fraction);
}

TEST_P(Preset, SetsTheShearTimeStepAndInertialNumberCeiling) {
  v1::ShearOptions spec;
  spec.set_accuracy(GetParam().accuracy);
  auto o = ShearOptionsFromProto(spec, "spec.shear_test.shear");
  ASSERT_TRUE(o.ok()) << o.status().message();
  const AccuracyPreset& p = *GetParam().preset;
  EXPECT_DOUBLE_EQ(o->rayleigh_fraction, p.rayleigh_fraction);
  EXPECT_DOUBLE_EQ(o->contact_fraction, p.rayleigh_fraction);
  EXPECT_DOUBLE_EQ(o->max_inertial_number, p.max_inertial_number);
  EXPECT_EQ(o->accuracy, p.name);
}

TEST_P(Preset, ReachesBothPartsOfACampaign) {
  v1::CampaignSpec spec;
  spec.mutable_specimen()->set_accuracy(GetParam().accuracy);
  spec.mutable_shear()->set_accuracy(GetParam().accuracy);
  auto o = CampaignOptionsFromProto(spec, "spec.campaign", kNoTemplates);
  ASSERT_TRUE(o.ok()) << o.status().message();
  const AccuracyPreset& p = *GetParam().preset;
  EXPECT_DOUBLE_EQ(o->specimen.rayleigh_fraction, p.rayleigh_fraction);
  EXPECT_DOUBLE_EQ(o->shear.rayleigh_fraction, p.rayleigh_fraction);
  EXPECT_DOUBLE_EQ(o->shear.max_inertial_number, p.max_inertial_number);
}

INSTANTIATE_TEST_SUITE_P(Accuracy, Preset,
                         ::testing::Values(PresetCase{v1::ACCURACY_FAST, &kFastAccuracy},
                                           PresetCase{v1::ACCURACY_DEFAULT, &kDefaultAccuracy},
                                           PresetCase{v1::ACCURACY_ACCURATE, &kAccurateAccuracy},
                                           PresetCase{v1::ACCURACY_CAMPAIGN, &kCampaignAccuracy}),
                         [](const ::testing::TestParamInfo<PresetCase>& p) {
                           return std::string(p.param.preset->name);
                         });

TEST(PresetMapping, UnspecifiedLeavesTheKnobs) {
  v1::ShearOptions spec;
  spec.set_shear_velocity_m_s(0.02);
  spec.set_rayleigh_fraction(0.15);
  auto o = ShearOptionsFromProto(spec, "spec.shear_test.shear");
  ASSERT_TRUE(o.ok()) << o.status().message();
  EXPECT_DOUBLE_EQ(o->shear_velocity_m_s, 0.02);
  EXPECT_DOUBLE_EQ(o->rayleigh_fraction, 0.15);
  EXPECT_EQ(o->max_inertial_number, 0.0);
  EXPECT_TRUE(o->accuracy.empty());
  // All zero: the engine's defaults, which are the default preset's time step.
  auto d = ShearOptionsFromProto(v1::ShearOptions{}, "spec.shear_test.shear");
  ASSERT_TRUE(d.ok());
  EXPECT_DOUBLE_EQ(d->rayleigh_fraction, kDefaultAccuracy.rayleigh_fraction);
  EXPECT_DOUBLE_EQ(d->shear_velocity_m_s, 1e-3);
  EXPECT_EQ(d->max_inertial_number, 0.0);
}

void ExpectInvalid(const Status& s, const std::string& message) {
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), message);
}

TEST(PresetConflict, ShearTimeStepIsRefusedNamingBothFields) {
  v1::ShearOptions spec;
  spec.set_accuracy(v1::ACCURACY_FAST);
  spec.set_rayleigh_fraction(0.1);
  ExpectInvalid(ShearOptionsFromProto(spec, "spec.shear_test.shear").status(),
                "spec.shear_test.shear.rayleigh_fraction: set either accuracy (ACCURACY_FAST "
                "sets it to 0.2) or rayleigh_fraction, not both");
}

TEST(PresetConflict, ShearVelocityIsRefusedNamingBothFields) {
  v1::ShearOptions spec;
  spec.set_accuracy(v1::ACCURACY_ACCURATE);
  spec.set_shear_velocity_m_s(1e-3);
  ExpectInvalid(ShearOptionsFromProto(spec, "spec.shear_test.shear").status(),
                "spec.shear_test.shear.shear_velocity_m_s: set either accuracy "
                "(ACCURACY_ACCURATE sets it from the inertial number I = 0.0001 when the test "
                "starts) or shear_velocity_m_s, not both");
}

TEST(PresetConflict, SpecimenTimeStepIsRefusedNamingBothFields) {
  v1::SpecimenSpec spec;
  spec.set_accuracy(v1::ACCURACY_DEFAULT);
  spec.set_rayleigh_fraction(0.2);
  ExpectInvalid(SpecimenOptionsFromProto(spec, "spec.specimen", kNoTemplates).status(),
                "spec.specimen.rayleigh_fraction: set either accuracy (ACCURACY_DEFAULT sets it "
                "to 0.1) or rayleigh_fraction, not both");
  spec.set_rayleigh_fraction(0.0);
  spec.set_contact_fraction(0.2);
  ExpectInvalid(SpecimenOptionsFromProto(spec, "spec.specimen", kNoTemplates).status(),
                "spec.specimen.contact_fraction: set either accuracy (ACCURACY_DEFAULT sets it "
                "to 0.1) or contact_fraction, not both");
}

TEST(TimeStepRuleField, SpecimenAndShearTakeTheRuleAndFraction) {
  v1::SpecimenSpec spec;
  auto d = SpecimenOptionsFromProto(spec, "spec.specimen", kNoTemplates);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d->time_step_rule, TimeStepRule::kAuto);  // "" → the engine's default
  spec.set_time_step_rule("auto");
  spec.set_contact_fraction(0.2);
  auto o = SpecimenOptionsFromProto(spec, "spec.specimen", kNoTemplates);
  ASSERT_TRUE(o.ok()) << o.status().message();
  EXPECT_EQ(o->time_step_rule, TimeStepRule::kAuto);
  EXPECT_DOUBLE_EQ(o->contact_fraction, 0.2);
  v1::ShearOptions shear;
  shear.set_time_step_rule("contact");
  auto s = ShearOptionsFromProto(shear, "spec.shear_test.shear");
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->time_step_rule, TimeStepRule::kContact);
  EXPECT_EQ(s->contact_fraction, 0.0);  // 0 → kDefaultContactFraction
}

TEST(TimeStepRuleField, UnknownRuleAndFractionOutOfRangeAreRefusedNamingTheField) {
  v1::SpecimenSpec spec;
  spec.set_time_step_rule("smallest");
  ExpectInvalid(SpecimenOptionsFromProto(spec, "spec.specimen", kNoTemplates).status(),
                "spec.specimen.time_step_rule = 'smallest' is not a time-step rule; allowed: "
                "'rayleigh', 'contact', 'auto'");
  v1::ShearOptions shear;
  shear.set_contact_fraction(0.5);
  ExpectInvalid(ShearOptionsFromProto(shear, "spec.shear_test.shear").status(),
                "spec.shear_test.shear.contact_fraction = 0.5 is outside the allowed range (0, "
                "0.3] (0 → 0.1)");
  shear.set_contact_fraction(-0.1);
  ExpectInvalid(ShearOptionsFromProto(shear, "spec.shear_test.shear").status(),
                "spec.shear_test.shear.contact_fraction = -0.1 is outside the allowed range [0, "
                "inf)  (0 → default)");
}

TEST(PresetConflict, CampaignPartsAreNamedByTheirPath) {
  v1::CampaignSpec spec;
  spec.mutable_shear()->set_accuracy(v1::ACCURACY_FAST);
  spec.mutable_shear()->set_shear_velocity_m_s(0.01);
  const Status s = CampaignOptionsFromProto(spec, "spec.campaign", kNoTemplates).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message().rfind("spec.campaign.shear.shear_velocity_m_s: set either accuracy "
                              "(ACCURACY_FAST",
                              0),
            0u)
      << s.message();
  v1::CampaignSpec sp;
  sp.mutable_specimen()->set_accuracy(v1::ACCURACY_ACCURATE);
  sp.mutable_specimen()->set_rayleigh_fraction(0.05);
  const Status t = CampaignOptionsFromProto(sp, "spec.campaign", kNoTemplates).status();
  EXPECT_EQ(t.message(),
            "spec.campaign.specimen.rayleigh_fraction: set either accuracy (ACCURACY_ACCURATE "
            "sets it to 0.05) or rayleigh_fraction, not both");
}

TEST(PresetConflict, UnknownPresetIsRefusedWithTheAllowedNames) {
  const std::string names =
      "is not one of ACCURACY_UNSPECIFIED, ACCURACY_FAST, ACCURACY_DEFAULT, ACCURACY_ACCURATE, "
      "ACCURACY_CAMPAIGN";
  v1::ShearOptions shear;
  shear.set_accuracy(static_cast<v1::Accuracy>(7));
  ExpectInvalid(ShearOptionsFromProto(shear, "spec.shear_test.shear").status(),
                "spec.shear_test.shear.accuracy = 7 " + names);
  v1::SpecimenSpec specimen;
  specimen.set_accuracy(static_cast<v1::Accuracy>(-1));
  ExpectInvalid(
      SpecimenOptionsFromProto(specimen, "spec.shear_test.specimen", kNoTemplates).status(),
      "spec.shear_test.specimen.accuracy = -1 " + names);
}

// A 150-sphere specimen made in the job and sheared 2 % with ACCURACY_FAST (0.2 t_R, I ≤ 1e-3):
// the file records the velocity chosen, v = I H / d √(σn/ρ) with the file's own H and d.
TEST(PresetRun, FastShearTestRecordsTheVelocityOfItsInertialNumberCeiling) {
  v1::ShearTestSpec spec;
  v1::SpecimenSpec* sp = spec.mutable_specimen();
  sp->set_particle_count(150);
  sp->mutable_box_size_m()->set_x(8e-3);
  sp->mutable_box_size_m()->set_y(8e-3);
  sp->mutable_box_size_m()->set_z(25e-3);
  sp->set_wall_speed_m_s(0.2);
  sp->set_max_time_s(0.5);
  sp->set_target_stress_pa(50e3);
  sp->set_accuracy(v1::ACCURACY_FAST);
  v1::ShearOptions* sh = spec.mutable_shear();
  sh->set_max_shear_ratio(0.02);
  sh->set_accuracy(v1::ACCURACY_FAST);

  LabJob job;
  job.kind = v1::JOB_KIND_SHEAR_TEST;
  auto specimen = SpecimenOptionsFromProto(*sp, "spec.shear_test.specimen", kNoTemplates);
  ASSERT_TRUE(specimen.ok()) << specimen.status().message();
  job.specimen = specimen.value();
  auto shear = ShearOptionsFromProto(*sh, "spec.shear_test.shear");
  ASSERT_TRUE(shear.ok()) << shear.status().message();
  job.shear = shear.value();
  job.shear.keep_force_chains = false;
  const std::string path =
      (std::filesystem::temp_directory_path() / "graindem_test_preset_shear.h5").string();
  LabJobOptions options;
  options.output_path = path;
  auto summary = RunLabJob(job, options);
  ASSERT_TRUE(summary.ok()) << summary.status().message();

  H5::H5File file(path, H5F_ACC_RDONLY);
  const H5::Group root = file.openGroup("/");
  const double v = h5::ReadDoubleAttribute(root, "shear_velocity_m_s");
  const double i0 = h5::ReadDoubleAttribute(root, "start_inertial_number");
  const double h = h5::ReadDoubleAttribute(root, "start_height_m");
  const double d = h5::ReadDoubleAttribute(root, "mean_diameter_m");
  const double sn = h5::ReadDoubleAttribute(root, "normal_stress_target_pa");
  EXPECT_EQ(h5::ReadStringAttribute(root, "accuracy"), "fast");
  EXPECT_EQ(h5::ReadStringAttribute(root, "shear_velocity_source"), "max_inertial_number");
  EXPECT_DOUBLE_EQ(h5::ReadDoubleAttribute(root, "rayleigh_fraction"), 0.2);
  EXPECT_DOUBLE_EQ(h5::ReadDoubleAttribute(root, "max_inertial_number"), 1e-3);
  EXPECT_DOUBLE_EQ(sn, 50e3);
  // The consolidated specimen: H between the walls well below the 25 mm it was poured into,
  // d the number mean of 1–2 mm diameters drawn by mass (the default basis): 4/3 mm.
  EXPECT_GT(h, 5e-3);
  EXPECT_LT(h, 20e-3);
  EXPECT_NEAR(d, 4.0 / 3.0 * 1e-3, 0.1e-3);
  EXPECT_NEAR(v, 1e-3 * h / d * std::sqrt(sn / 2600.0), 1e-12 * v);
  EXPECT_LE(i0, 1e-3 * (1.0 + 1e-12));
  EXPECT_NEAR(i0, 1e-3, 1e-12);
  // Over the test the sample dilates (H grows) and the servo holds σn: the series' I stays at
  // the ceiling within the servo's σn deviation.
  const std::vector<double> inertial = h5::ReadDoubles(file, "/series/inertial_number");
  ASSERT_GT(inertial.size(), 2u);
  double mean = 0.0;
  for (size_t k = 1; k < inertial.size(); ++k) mean += inertial[k];
  mean /= static_cast<double>(inertial.size() - 1);
  EXPECT_NEAR(mean, 1e-3, 0.1e-3);
  file.close();
  std::filesystem::remove(path);
  std::filesystem::remove(path.substr(0, path.size() - 3) + ".xdmf");
}

}  // namespace
}  // namespace graindem::jobs
