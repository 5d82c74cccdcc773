// Runs a generic scene job: the engine's stage loop (engine/scenes/stage.h) plus what a service
// needs on top — periodic durable checkpoints, resuming from the last one, graceful
// interruption, and progress with access to the live World (for force-chain snapshots).
// `graindem run --local` and graindemd both run scenes through this function, so a local run
// and a server run of one spec produce the same datasets.
//
// Without a work folder the result is written straight to `output_path` (a single segment). With one, the result is written in segments (server/jobs/result_segments.h)
// and joined at the end; checkpoints go to `work_dir/checkpoint.bin`.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "engine/core/status.h"
#include "engine/physics/world.h"
#include "engine/scenes/scene.h"
#include "engine/scenes/scene_runner.h"

namespace graindem::jobs {

struct SceneJobProgress {
  std::int64_t step = 0;
  std::int64_t total_steps = 0;
  double time = 0.0;            // simulated [s]
  double duration = 0.0;        // simulated at the end [s]
  double kinetic_energy = 0.0;  // translational + rotational [J]
  double steps_per_second = 0.0;  // this attempt's engine throughput
  double eta_seconds = 0.0;       // wall-clock estimate of the time left [s]
};

struct SceneJobOptions {
  std::string output_path;  // HDF5 result; empty → no file
  std::string scene_json;   // stored verbatim in the file
  int threads = 0;          // engine (OpenMP) threads; 0 → the OpenMP default
  const std::atomic<bool>* cancel = nullptr;     // set → stop with CANCELLED
  // Set → write a checkpoint and stop with UNAVAILABLE (the job resumes later).
  const std::atomic<bool>* interrupt = nullptr;
  std::string work_dir;                 // checkpoints and result segments; empty → none
  // Written into every checkpoint; a checkpoint in work_dir with another job id or spec digest,
  // or one that cannot be read (another build's format), is refused (the work folder is
  // cleared and the run starts from step 0).
  std::string job_id;
  std::string spec_digest;
  double checkpoint_interval_s = 30.0;  // wall clock between checkpoints [s]; ≤ 0 → only on interrupt
  double progress_interval_s = 0.02;    // at most one progress call per this wall time [s]
  // Called at time-series samples (at most once per progress_interval_s, and always at the
  // end) on the engine thread: keep it short.
  std::function<void(const World&, const SceneJobProgress&)> progress;
  // Called after each durable checkpoint with its step.
  std::function<void(std::int64_t step)> checkpointed;
};

struct SceneJobResult {
  RunSummary summary;
  bool resumed = false;          // continued from a checkpoint
  std::int64_t resumed_from_step = 0;
  std::string refused_checkpoint;  // why a checkpoint found was not taken; empty if none was
};

StatusOr<SceneJobResult> RunSceneJob(const SceneDescription& scene, const SceneJobOptions& options);

// The checkpoint file and the result segment paths inside a work folder.
std::string CheckpointPath(const std::string& work_dir);
std::string SegmentPath(const std::string& work_dir, int index);

}  // namespace graindem::jobs
