// Runs the laboratory jobs — specimen generation, a direct shear test (of a stored specimen or
// of one made in the same job) and a campaign — with what a service needs on top of the engine
// stages (engine/scenes/specimen.h, direct_shear.h, campaign.h): one progress stream across
// the stages with an overall fraction and ETA, cancellation, graceful interruption, and the
// result file written under a temporary name and renamed.
//
// Durability: with a work folder (claimed for the job id and spec digest, ClaimWorkDir), every
// laboratory job checkpoints
//   - within its long stages, consolidation and shear: every checkpoint_interval_s of wall
//     clock and once at a drain, the stage's whole state (World, servo, controller, counters,
//     the series and snapshots recorded so far) in `stage.bin` (lab_checkpoint_file.h);
//   - between its stages: a shear test that makes its own specimen keeps the consolidated
//     specimen (`specimen.h5` + `.done`), a campaign each test's (`specimen-NN.h5`);
//   - between a campaign's tests: each finished test (`test-NN.bin`).
// Run again after a crash or a drain, the job takes the finished tests as they are, shears a
// kept specimen instead of making it again, and continues a stage from its last checkpoint.
// The engine is deterministic (same seed, any thread count) and every checkpoint holds its
// state bit for bit, so the result is the same as an uninterrupted run's.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "engine/core/status.h"
#include "engine/scenes/campaign.h"
#include "engine/scenes/direct_shear.h"
#include "engine/scenes/specimen.h"
#include "graindem/v1/jobs.pb.h"

namespace graindem::jobs {

struct LabJob {
  v1::JobKind kind = v1::JOB_KIND_UNSPECIFIED;  // SPECIMEN, SHEAR_TEST or CAMPAIGN
  SpecimenOptions specimen;        // SPECIMEN, and SHEAR_TEST without specimen_file
  std::string specimen_file;       // SHEAR_TEST of a stored specimen (a specimen job's result)
  DirectShearOptions shear;        // SHEAR_TEST
  CampaignOptions campaign;        // CAMPAIGN
};

struct LabJobProgress {
  std::string stage;         // "insertion", "consolidation", "shear"
  int test_index = 0;        // campaign: 1-based; 0 otherwise
  int test_count = 0;
  // Time steps of the whole job so far and its estimated total (every stage and test; the
  // stages ahead are planned from the options and the consolidation's figures).
  std::int64_t job_step = 0;
  std::int64_t job_total_steps = 0;
  double fraction = 0.0;     // job_step / job_total_steps, [0, 1]
  double eta_s = 0.0;        // wall clock left: the steps left over the measured rates [s]; 0 unknown
  double time_steps_per_second = 0.0;    // measured over the last 5–10 s of the current stage
  double member_steps_per_second = 0.0;  // engine throughput of the current stage
  LabProgress figures;       // of the current stage
};

struct LabJobOptions {
  std::string output_path;  // HDF5 result (temporary name, renamed on success)
  int threads = 0;          // engine (OpenMP) threads; 0 → the OpenMP default
  const std::atomic<bool>* cancel = nullptr;     // set → CANCELLED
  const std::atomic<bool>* interrupt = nullptr;  // set → UNAVAILABLE (the job runs again later)
  double progress_interval_s = 0.05;             // wall clock between progress calls [s]
  // Checkpoints (see above); empty → none. The folder is claimed for job_id and spec_digest
  // (ClaimWorkDir): another job's is cleared.
  std::string work_dir;
  std::string job_id;
  std::string spec_digest;
  // Wall clock between checkpoints within a stage [s]; ≤ 0 → only at a drain (interrupt).
  double checkpoint_interval_s = 30.0;
  // Called after each durable checkpoint within a stage with the stage's step.
  std::function<void(std::int64_t step)> checkpointed;
  std::function<void(const World&, const LabJobProgress&)> progress;
};

struct LabJobSummary {
  std::string file_name;        // "specimen.h5", "shear_test.h5", "campaign.h5"
  std::int64_t steps = 0;       // over every stage
  double simulated_time_s = 0.0;
  double wall_seconds = 0.0;
  int bodies = 0;
  int walls = 0;
  // Key figures, also printed by the CLI.
  double void_ratio = 0.0;                  // specimen (or first test)
  double peak_friction_angle_deg = 0.0;     // shear test: atan(τ_peak/σn); campaign: fit
  double residual_friction_angle_deg = 0.0;
  std::string time_step_rule;  // the last stage's TimeStepChoice::Describe()
  bool resumed_after_specimen = false;  // a consolidated specimen was taken from its checkpoint
  int resumed_tests = 0;                // campaign: finished tests taken from their checkpoints
  // Campaign: the steps later tests took over from the approach of a test before them this
  // attempt (the walls closed once; engine/scenes/campaign.h), not run again.
  std::int64_t approach_steps_shared = 0;
  // The stage continued from a checkpoint within it ("consolidation", "shear"; empty: none),
  // the campaign test it belongs to (0-based) and the step it went on after.
  std::string resumed_stage;
  int resumed_test = 0;
  std::int64_t resumed_from_step = 0;
  // Why a checkpoint found was not taken (unreadable, or of another job); empty if none was.
  std::string refused_checkpoint;
};

StatusOr<LabJobSummary> RunLabJob(const LabJob& job, const LabJobOptions& options);

// Its progress and summary as graindem.v1 messages: server/jobs/progress_to_proto.h,
// result_to_proto.h.

}  // namespace graindem::jobs
