// Checkpoints of laboratory jobs, inside the job's claimed work folder (ClaimWorkDir):
//   - a stage's state within a consolidation or a shear stage (engine/scenes/stage_checkpoint.h),
//     one file per job, replaced at each checkpoint;
//   - a campaign's finished test (its specimen's state and run and its ShearResult), one file
//     per test.
// Both name their owner (job name and spec digest) and are refused for any other; binary, in
// the host's layout (a file of another build is DATA_LOSS), written atomically and durably.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "engine/core/status.h"
#include "engine/scenes/campaign.h"
#include "engine/scenes/direct_shear.h"
#include "engine/scenes/specimen.h"

namespace graindem::jobs {

enum class LabStage : std::int32_t { kConsolidation = 1, kShear = 2 };

struct LabStageCheckpoint {
  std::string job_id;
  std::string spec_digest;
  std::int32_t test = 0;  // campaign: the test's index (0-based); 0 otherwise
  LabStage stage = LabStage::kConsolidation;
  std::shared_ptr<const ConsolidationStageState> consolidation;  // stage kConsolidation
  std::shared_ptr<const ShearStageState> shear;                  // stage kShear
};

Status WriteLabStageCheckpoint(const std::string& path, const LabStageCheckpoint& checkpoint);
// NOT_FOUND when there is none; DATA_LOSS when it cannot be read back.
StatusOr<LabStageCheckpoint> ReadLabStageCheckpoint(const std::string& path);

// A campaign's finished test. The ShearResult's options are not stored: they are the job's
// (CampaignShearOptions), which the reader sets back with the velocity the test ran at.
Status WriteCampaignTestFile(const std::string& path, const std::string& job_id,
                             const std::string& spec_digest, const CampaignTest& test);
// NOT_FOUND when there is none; DATA_LOSS when it cannot be read back or is another job's.
StatusOr<CampaignTest> ReadCampaignTestFile(const std::string& path, const std::string& job_id,
                                            const std::string& spec_digest,
                                            const DirectShearOptions& shear_options);

}  // namespace graindem::jobs
