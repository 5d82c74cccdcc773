// Checks a SubmitJob request field by field before anything is stored: every error is
// INVALID_ARGUMENT naming the field (NOT_FOUND for an unknown template), so a client learns what to fix without a job ever being created.
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/scenes/scene.h"
#include "graindem/v1/jobs.pb.h"
#include "server/jobs/lab_job_from_proto.h"
#include "server/jobs/lab_job_runner.h"
#include "server/jobs/template_job_runner.h"
#include "server/template_catalog.h"

namespace graindem::server {

struct ProblemLimits {
  std::int64_t max_bodies = 200000;    // spheres + clumps
  std::int64_t max_spheres = 2000000;  // member spheres: plain spheres + every clump's members
  std::int64_t max_steps = 1000000000;
};

struct ValidatedJob {
  v1::JobKind kind = v1::JOB_KIND_UNSPECIFIED;
  SceneDescription scene;  // JOB_KIND_SCENE
  std::string scene_json;  // stored in the result file
  std::int64_t steps = 0;  // JOB_KIND_SCENE; 0 (unknown in advance) for laboratory jobs
  jobs::LabJob lab;        // SPECIMEN, SHEAR_TEST, CAMPAIGN
  std::string specimen_job_id;  // SHEAR_TEST of a stored specimen: the specimen job's id
  jobs::TemplateBuild template_build;  // TEMPLATE
};

// `catalog` may be null: plain spheres only, no template jobs.
grpc::Status ValidateSubmit(const v1::SubmitJobRequest& request, const ProblemLimits& limits,
                            const TemplateCatalog* catalog, ValidatedJob* out);
// The engine-side job of a stored (already validated) spec.
grpc::Status JobOfSpec(const v1::JobSpec& spec, const TemplateCatalog* catalog, ValidatedJob* out);
// Every template name a spec refers to (specimen shapes, virtual-sand sources).
std::vector<std::string> TemplatesNamedBy(const v1::JobSpec& spec);

// "jobs/{job_id}" with job_id 1–63 characters [a-z0-9-] starting with a letter: nothing that
// could name another folder.
grpc::Status ParseJobName(const std::string& name, const char* field, std::string* job_id);
bool IsValidJobId(const std::string& id);
bool IsValidRequestId(const std::string& id);

}  // namespace graindem::server
