// Job summaries (server/jobs/*_job_runner.h) → graindem.v1.ResultInfo: the figures a finished
// job reports besides its result file (whose name, size and digest the job manager adds).
#pragma once

#include "engine/scenes/scene_runner.h"
#include "graindem/v1/jobs.pb.h"
#include "server/jobs/lab_job_runner.h"
#include "server/jobs/template_job_runner.h"

namespace graindem::jobs {

void ToResultProto(const RunSummary& s, v1::ResultInfo* out);
void ToResultProto(const LabJobSummary& s, v1::ResultInfo* out);
// `names`: the templates the job made ("templates/{id}"), in order.
void ToResultProto(const TemplateJobSummary& s, const std::vector<std::string>& names,
                   v1::ResultInfo* out);

}  // namespace graindem::jobs
