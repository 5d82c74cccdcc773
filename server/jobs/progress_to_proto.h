// Job progress (server/jobs/scene_job_runner.h, lab_job_runner.h) → graindem.v1.Progress, as
// graindemd publishes it to watchers and `graindem run --local` prints it.
#pragma once

#include "graindem/v1/jobs.pb.h"
#include "server/jobs/lab_job_runner.h"
#include "server/jobs/scene_job_runner.h"

namespace graindem::jobs {

void ToProgressProto(const SceneJobProgress& p, v1::Progress* out);
void ToProgressProto(const LabJobProgress& p, v1::Progress* out);

}  // namespace graindem::jobs
