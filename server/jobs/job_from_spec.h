// graindem.v1.JobSpec → the engine-side job it describes: a scene, a laboratory job (specimen,
// shear test, campaign) or a template build, with every default filled in. graindemd (when a
// job is submitted, and again when a worker runs its stored spec) and `graindem run --local`
// both go through this one function. It checks what the mapping needs (field ranges, known
// templates); the server's limits (bodies, steps) are server/job_validation.h's part.
// Every error names the proto field path, e.g. "spec.specimen.diameter_min_m: ...".
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/scenes/scene.h"
#include "graindem/v1/jobs.pb.h"
#include "server/jobs/lab_job_runner.h"
#include "server/jobs/template_catalog.h"
#include "server/jobs/template_job_runner.h"

namespace graindem::jobs {

struct EngineJob {
  v1::JobKind kind = v1::JOB_KIND_UNSPECIFIED;
  SceneDescription scene;  // JOB_KIND_SCENE
  std::string scene_json;  // JOB_KIND_SCENE: stored in the result file
  LabJob lab;              // SPECIMEN, SHEAR_TEST, CAMPAIGN
  std::string specimen_job_id;  // SHEAR_TEST of a stored specimen: the specimen job's id
  TemplateBuild template_build;  // TEMPLATE
};

// `catalog` may be null: plain spheres only, no template jobs.
Status EngineJobOfSpec(const v1::JobSpec& spec, const TemplateCatalog* catalog, EngineJob* out);

// Every template name a spec refers to (specimen shapes, virtual-sand sources).
std::vector<std::string> TemplatesNamedBy(const v1::JobSpec& spec);

// Job ids: 1–63 characters [a-z0-9-] starting with a letter, nothing that could name another
// folder. JobIdOfName takes "jobs/{job_id}"; INVALID_ARGUMENT naming `field` otherwise.
bool IsValidJobId(const std::string& id);
Status JobIdOfName(const std::string& name, const std::string& field, std::string* job_id);

}  // namespace graindem::jobs
