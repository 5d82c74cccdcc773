// Checks a SubmitJob request field by field before anything is stored: every error is
// INVALID_ARGUMENT naming the field (or FAILED_PRECONDITION for a job kind this server cannot
// run yet), so a client learns what to fix without a job ever being created.
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <string>

#include "engine/scenes/scene.h"
#include "graindem/v1/jobs.pb.h"

namespace graindem::server {

struct ProblemLimits {
  std::int64_t max_bodies = 200000;
  std::int64_t max_steps = 1000000000;
};

struct ValidatedJob {
  v1::JobKind kind = v1::JOB_KIND_UNSPECIFIED;
  SceneDescription scene;
  std::string scene_json;  // stored in the result file
  std::int64_t steps = 0;
};

grpc::Status ValidateSubmit(const v1::SubmitJobRequest& request, const ProblemLimits& limits,
                            ValidatedJob* out);
// The engine-side scene of a stored (already validated) spec.
grpc::Status SceneOfSpec(const v1::JobSpec& spec, ValidatedJob* out);

// "jobs/{job_id}" with job_id 1–63 characters [a-z0-9-] starting with a letter: nothing that
// could name another folder.
grpc::Status ParseJobName(const std::string& name, const char* field, std::string* job_id);
bool IsValidJobId(const std::string& id);
bool IsValidRequestId(const std::string& id);

}  // namespace graindem::server
