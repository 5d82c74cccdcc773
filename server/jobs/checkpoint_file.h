// A job checkpoint: whose it is (job id and spec digest), the engine's WorldState (bit-exact continuation) plus what the job runner
// needs to go on from there: how many result segments are already committed, and the
// engine time spent so far. Binary, little-endian host layout, written atomically; a file from
// another build or a torn file is rejected (DATA_LOSS) rather than half-read.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/status.h"
#include "engine/physics/world.h"

namespace graindem::jobs {

struct Checkpoint {
  // Whose it is: the job's name (jobs/{id}) and a digest of its spec. A checkpoint found in a
  // work folder is taken only by the job and spec that wrote it.
  std::string job_id;
  std::string spec_digest;
  WorldState state;
  std::int32_t segments_committed = 0;  // result segments 0 … n−1 are complete on disk
  double compute_seconds = 0.0;         // engine wall-clock time before this checkpoint [s]
  double kinetic_energy_initial = 0.0;  // [J], for the run summary
};

std::string SerializeCheckpoint(const Checkpoint& checkpoint);
StatusOr<Checkpoint> ParseCheckpoint(const std::string& bytes);

Status WriteCheckpointFile(const std::string& path, const Checkpoint& checkpoint);
// NOT_FOUND when there is none; DATA_LOSS when it cannot be read back.
StatusOr<Checkpoint> ReadCheckpointFile(const std::string& path);

// Stage checkpoints of laboratory and template jobs (a consolidated specimen, each template
// built) live in a work folder that names its owner in `owner` (the job's name and spec
// digest). Claims `work_dir` for this job: kept when it is already this job's (*resumable =
// true), otherwise cleared and marked as this job's. An empty work_dir claims nothing.
Status ClaimWorkDir(const std::string& work_dir, const std::string& job_id,
                    const std::string& spec_digest, bool* resumable);

}  // namespace graindem::jobs
