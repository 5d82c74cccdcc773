// Job validation (server/job_validation.h): names and this server's limits, each refusal
// naming the field, before a job exists.
#include <gtest/gtest.h>

#include "server/job_validation.h"
#include "tests/server/sphere_drop_scene.h"

namespace graindem::server {
namespace {

v1::SubmitJobRequest SceneRequest(int spheres) {
  testing::SphereDropOptions o;
  o.spheres = spheres;
  o.duration_s = 0.01;
  v1::SubmitJobRequest r;
  r.mutable_spec()->set_scene_json(testing::SphereDropSceneJson(o));
  return r;
}

grpc::Status Validate(const v1::SubmitJobRequest& r, const ProblemLimits& limits,
                      ValidatedJob* out = nullptr) {
  ValidatedJob scratch;
  return ValidateSubmit(r, limits, nullptr, out != nullptr ? out : &scratch);
}

void ExpectRefused(const grpc::Status& s, grpc::StatusCode code, const std::string& field) {
  EXPECT_EQ(s.error_code(), code) << s.error_message();
  EXPECT_EQ(s.error_message().rfind(field, 0), 0u) << s.error_message();
}

TEST(JobValidation, ASceneWithinTheLimitsIsMappedAndItsStepsCounted) {
  ValidatedJob v;
  ASSERT_TRUE(Validate(SceneRequest(8), {}, &v).ok());
  EXPECT_EQ(v.job.kind, v1::JOB_KIND_SCENE);
  EXPECT_EQ(v.job.scene.spheres.size(), 8u);
  EXPECT_GT(v.steps, 0);
  // The step limit is inclusive: exactly the job's steps pass, one fewer refuses it.
  ProblemLimits tight;
  tight.max_steps = v.steps;
  EXPECT_TRUE(Validate(SceneRequest(8), tight).ok());
  tight.max_steps = v.steps - 1;
  ExpectRefused(Validate(SceneRequest(8), tight), grpc::StatusCode::INVALID_ARGUMENT,
                "spec.scene_json.duration_s");
}

TEST(JobValidation, BodiesAndMemberSpheresAboveTheLimitsAreRefused) {
  ProblemLimits limits;
  limits.max_bodies = 7;
  ExpectRefused(Validate(SceneRequest(8), limits), grpc::StatusCode::INVALID_ARGUMENT,
                "spec.scene_json.bodies: 8 bodies");
  limits.max_bodies = 8;
  limits.max_spheres = 7;
  ExpectRefused(Validate(SceneRequest(8), limits), grpc::StatusCode::INVALID_ARGUMENT,
                "spec.scene_json.clumps: 8 member spheres");
}

TEST(JobValidation, NamesAreCheckedBeforeTheSpec) {
  v1::SubmitJobRequest r = SceneRequest(8);
  r.set_request_id("has space");
  ExpectRefused(Validate(r, {}), grpc::StatusCode::INVALID_ARGUMENT, "request_id");
  r.set_request_id(std::string(65, 'a'));
  ExpectRefused(Validate(r, {}), grpc::StatusCode::INVALID_ARGUMENT, "request_id");
  r.set_request_id("retry-1.A_b");
  EXPECT_TRUE(Validate(r, {}).ok());
  for (const char* bad : {"job-1", "jobs/", "jobs/Upper", "jobs/1abc", "jobs/../x", "jobs/a/b"}) {
    r.set_job_id(bad);
    ExpectRefused(Validate(r, {}), grpc::StatusCode::INVALID_ARGUMENT, "job_id");
  }
  r.set_job_id("jobs/my-run-2");
  EXPECT_TRUE(Validate(r, {}).ok());
  r.mutable_spec()->set_display_name(std::string(201, 'x'));
  ExpectRefused(Validate(r, {}), grpc::StatusCode::INVALID_ARGUMENT, "spec.display_name");
  ExpectRefused(Validate(v1::SubmitJobRequest(), {}), grpc::StatusCode::INVALID_ARGUMENT,
                "spec: required");
}

TEST(JobValidation, ASpecWithoutAKindOrWithABadSceneNamesTheField) {
  v1::SubmitJobRequest r;
  r.mutable_spec()->set_display_name("nothing to run");
  ExpectRefused(Validate(r, {}), grpc::StatusCode::INVALID_ARGUMENT, "spec: set one job kind");
  r.mutable_spec()->set_scene_json("{not json");
  ExpectRefused(Validate(r, {}), grpc::StatusCode::INVALID_ARGUMENT, "spec.scene_json: ");
}

TEST(JobValidation, LaboratoryJobsAreCheckedForParticlesAndStepsWithoutRunning) {
  v1::SubmitJobRequest r;
  r.mutable_spec()->mutable_specimen()->set_particle_count(500);
  ProblemLimits limits;
  limits.max_bodies = 499;
  ExpectRefused(Validate(r, limits), grpc::StatusCode::INVALID_ARGUMENT,
                "spec.specimen: about 500 particles");
  limits.max_bodies = 500;
  EXPECT_TRUE(Validate(r, limits).ok());
  // The consolidation's time limit alone needs more steps than a tiny step limit.
  limits.max_steps = 10;
  ExpectRefused(Validate(r, limits), grpc::StatusCode::INVALID_ARGUMENT,
                "spec.specimen.consolidation.max_time_s");
  // A shear test of a stored specimen names that job, by a valid name.
  v1::SubmitJobRequest shear;
  shear.mutable_spec()->mutable_shear_test()->set_specimen_job("specimen-1");
  ExpectRefused(Validate(shear, {}), grpc::StatusCode::INVALID_ARGUMENT,
                "spec.shear_test.specimen_job");
  shear.mutable_spec()->mutable_shear_test()->set_specimen_job("jobs/specimen-1");
  ValidatedJob v;
  ASSERT_TRUE(Validate(shear, {}, &v).ok());
  EXPECT_EQ(v.job.specimen_job_id, "specimen-1");
  EXPECT_EQ(v.job.kind, v1::JOB_KIND_SHEAR_TEST);
}

TEST(JobValidation, TemplateJobsNeedATemplateLibrary) {
  v1::SubmitJobRequest r;
  r.mutable_spec()->mutable_template_build()->set_template_id("made");
  ExpectRefused(Validate(r, {}), grpc::StatusCode::FAILED_PRECONDITION, "spec.template_build");
}

}  // namespace
}  // namespace graindem::server
