// Checks a SubmitJob request field by field before anything is stored: the names (request id,
// job id, display name) and this server's limits (bodies, member spheres, time steps). The
// spec → engine mapping itself is server/jobs/job_from_spec.h's. Every error is
// INVALID_ARGUMENT naming the field (NOT_FOUND for an unknown template), so a client learns what
// to fix without a job ever being created.
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <string>
#include <vector>

#include "graindem/v1/jobs.pb.h"
#include "server/jobs/job_from_spec.h"
#include "server/jobs/template_catalog.h"

namespace graindem::server {

struct ProblemLimits {
  std::int64_t max_bodies = 200000;    // spheres + clumps
  std::int64_t max_spheres = 2000000;  // member spheres: plain spheres + every clump's members
  std::int64_t max_steps = 1000000000;
};

struct ValidatedJob {
  jobs::EngineJob job;     // the spec's engine-side job (server/jobs/job_from_spec.h)
  std::int64_t steps = 0;  // JOB_KIND_SCENE; 0 (unknown in advance) for laboratory jobs
};

// `catalog` may be null: plain spheres only, no template jobs.
grpc::Status ValidateSubmit(const v1::SubmitJobRequest& request, const ProblemLimits& limits,
                            const jobs::TemplateCatalog* catalog, ValidatedJob* out);

// "jobs/{job_id}" with job_id 1–63 characters [a-z0-9-] starting with a letter: nothing that
// could name another folder (jobs::JobIdOfName as a gRPC status).
grpc::Status ParseJobName(const std::string& name, const char* field, std::string* job_id);
using jobs::IsValidJobId;
bool IsValidRequestId(const std::string& id);

}  // namespace graindem::server
