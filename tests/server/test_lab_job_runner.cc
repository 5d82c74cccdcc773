// Laboratory jobs interrupted within their stages and between a campaign's tests, resumed from
// their checkpoints: the result files equal an uninterrupted run's, bit for bit (every dataset
// and attribute but the wall-clock times), and each attempt went on from where the one before
// stopped, not from step 0.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "server/jobs/job_from_spec.h"
#include "server/jobs/lab_checkpoint_file.h"
#include "server/jobs/lab_job_runner.h"
#include "tests/server/hdf5_compare.h"
#include "tests/support/test_dir.h"

namespace graindem::jobs {
namespace {

namespace fs = std::filesystem;

// A 12-sphere box consolidated in about 18 000 steps (0.6 s on one core) and sheared 1 %
// in about 30 000 more.
const std::string kBox =
    R"("particle_count": 12, "box_size_m": {"x": 0.006, "y": 0.006, "z": 0.01}, "wall_speed_m_s": 0.5)";

LabJob LabJobOfJson(const std::string& json) {
  v1::JobSpec spec;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &spec).ok()) << json;
  EngineJob job;
  const Status s = EngineJobOfSpec(spec, nullptr, &job);
  EXPECT_TRUE(s.ok()) << s.message();
  return job.lab;
}

class LabResume : public ::testing::Test {
 protected:
  // In memory where the machine has a tmpfs at /dev/shm: these tests write a thousand durable
  // checkpoints, and an fsync on a busy disk costs milliseconds each (the code path is the same).
  void SetUp() override {
    const char* name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::error_code ec;
    const fs::path shm = "/dev/shm";
    if (fs::is_directory(shm, ec)) {
      dir_ = shm / ("graindem_lab_resume_" + std::to_string(::getpid()) + "_" + name);
      fs::remove_all(dir_, ec);
      if (fs::create_directories(dir_, ec) && !ec) return;
    }
    dir_ = graindem::testing::FreshTestDir("graindem_lab_resume_");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  LabJobOptions Options(const std::string& name) const {
    LabJobOptions o;
    o.output_path = Path(name + ".h5");
    o.work_dir = Path(name + "-work");
    o.job_id = "jobs/" + name;
    o.spec_digest = "digest-of-" + name;
    return o;
  }

  // One attempt with a checkpoint every 100 steps, interrupted (as a drain) right after its
  // `stop_after`-th checkpoint; 0 → never interrupted.
  StatusOr<LabJobSummary> Attempt(const LabJob& job, LabJobOptions o, int stop_after,
                                  std::vector<std::int64_t>* steps) {
    std::atomic<bool> interrupt{false};
    int saved = 0;
    o.interrupt = &interrupt;
    o.checkpoint_interval_s = 1e-9;
    o.checkpointed = [&](std::int64_t step) {
      steps->push_back(step);
      if (++saved == stop_after) interrupt = true;
    };
    return RunLabJob(job, o);
  }

  // Runs `job` uninterrupted and then in attempts each stopped after a few checkpoints until
  // it succeeds; the files must be equal and every attempt after the first must have resumed.
  // The last attempt resumes the last stage, so it takes the specimen (`after_specimen`) and
  // the finished tests (`finished_tests`) from their checkpoints.
  void ExpectResumedRunsEqualUninterrupted(const std::string& name, const LabJob& job,
                                           int expect_interruptions, bool after_specimen,
                                           int finished_tests) {
    LabJobOptions reference = Options(name + "-reference");
    StatusOr<LabJobSummary> ref = RunLabJob(job, reference);
    ASSERT_TRUE(ref.ok()) << ref.status().message();
    EXPECT_TRUE(ref->resumed_stage.empty());

    const LabJobOptions o = Options(name);
    int interruptions = 0;
    bool succeeded = false;
    std::vector<std::int64_t> steps;
    std::string resumed_stages;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const size_t before = steps.size();
      StatusOr<LabJobSummary> r = Attempt(job, o, 40 + 15 * (attempt % 3), &steps);
      if (attempt > 0 && (r.ok() || r.status().code() == StatusCode::kUnavailable)) {
        // Every attempt after one that saved a checkpoint goes on from something kept.
        if (r.ok()) {
          EXPECT_TRUE(!r->resumed_stage.empty() || r->resumed_after_specimen ||
                      r->resumed_tests > 0)
              << "attempt " << attempt;
          if (!r->resumed_stage.empty()) {
            resumed_stages += r->resumed_stage + " ";
            EXPECT_GT(r->resumed_from_step, 0);
          }
        }
      }
      if (r.ok()) {
        EXPECT_EQ(r->steps, ref->steps);
        EXPECT_EQ(r->resumed_after_specimen, after_specimen) << name;
        EXPECT_EQ(r->resumed_tests, finished_tests) << name;
        EXPECT_EQ(graindem::testing::CompareResultFiles(reference.output_path, o.output_path), "")
            << name << " after " << interruptions << " interruptions";
        succeeded = true;
        break;
      }
      ASSERT_EQ(r.status().code(), StatusCode::kUnavailable) << r.status().message();
      EXPECT_NE(r.status().message().find("resumes from its last checkpoint"), std::string::npos);
      ASSERT_GT(steps.size(), before) << "an interrupted attempt saved no checkpoint";
      ++interruptions;
    }
    EXPECT_TRUE(succeeded) << name << ": not done after " << interruptions << " interruptions";
    EXPECT_GE(interruptions, expect_interruptions) << name;
    // One checkpoint per 100 steps of the job, plus the steps an interrupted attempt ran past
    // its last checkpoint (≤ 700: the drain is seen at the next progress call, every 500
    // steps, and stops at the next cancellation check, every 200): attempts that started
    // again from step 0 would have saved many more.
    EXPECT_LE(static_cast<std::int64_t>(steps.size()), ref->steps / 100 + 10 * interruptions)
        << name;
    std::printf("%s: %d interruptions, %zu checkpoints, resumed stages: %s\n", name.c_str(),
                interruptions, steps.size(), resumed_stages.c_str());
  }

  fs::path dir_;
};

TEST_F(LabResume, AShearTestInterruptedWithinBothStagesGivesTheUninterruptedResult) {
  const LabJob job = LabJobOfJson("{\"shear_test\": {\"specimen\": {" + kBox +
                                  "}, \"shear\": {\"max_shear_ratio\": 0.01}}}");
  ExpectResumedRunsEqualUninterrupted("shear", job, 6, true, 0);
}

TEST_F(LabResume, ASpecimenJobInterruptedWithinItsConsolidationGivesTheUninterruptedSpecimen) {
  const LabJob job = LabJobOfJson("{\"specimen\": {" + kBox + "}}");
  ExpectResumedRunsEqualUninterrupted("specimen", job, 3, false, 0);
}

TEST_F(LabResume, ACampaignInterruptedWithinAndBetweenItsTestsGivesTheUninterruptedResult) {
  const LabJob job = LabJobOfJson("{\"campaign\": {\"specimen\": {" + kBox +
                                  "}, \"normal_stresses_pa\": [25000, 50000], "
                                  "\"shear\": {\"max_shear_ratio\": 0.01}}}");
  ExpectResumedRunsEqualUninterrupted("campaign", job, 8, true, 1);
  // Uninterrupted, the 50 kPa test goes on from the 25 kPa test's approach (the reference above
  // did too, and the attempts whose 50 kPa test started after a restart closed the walls from
  // the start: the files are equal all the same).
  StatusOr<LabJobSummary> once = RunLabJob(job, Options("campaign-once"));
  ASSERT_TRUE(once.ok()) << once.status().message();
  EXPECT_GT(once->approach_steps_shared, 0);
  EXPECT_LT(once->approach_steps_shared, once->steps / 2);
}

TEST_F(LabResume, AStageCheckpointOfAnotherJobOrUnreadableIsDiscardedAndTheStageRunsFromItsStart) {
  const LabJob job = LabJobOfJson("{\"specimen\": {" + kBox + "}}");
  LabJobOptions o = Options("first");
  std::vector<std::int64_t> steps;
  ASSERT_EQ(Attempt(job, o, 2, &steps).status().code(), StatusCode::kUnavailable);
  StatusOr<LabStageCheckpoint> c = ReadLabStageCheckpoint(o.work_dir + "/stage.bin");
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->job_id, "jobs/first");
  ASSERT_NE(c->consolidation, nullptr);
  EXPECT_GT(c->consolidation->world.step, 0);
  // A stage checkpoint in the claimed folder that names another job is never taken: it is
  // discarded and the consolidation runs from its start, to the uninterrupted specimen.
  LabJobOptions reference = Options("reference");
  ASSERT_TRUE(RunLabJob(job, reference).ok());
  LabStageCheckpoint foreign = c.value();
  foreign.job_id = "jobs/other";
  ASSERT_TRUE(WriteLabStageCheckpoint(o.work_dir + "/stage.bin", foreign).ok());
  StatusOr<LabJobSummary> r = RunLabJob(job, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->resumed_stage.empty());
  EXPECT_NE(r->refused_checkpoint.find("jobs/other"), std::string::npos) << r->refused_checkpoint;
  EXPECT_EQ(graindem::testing::CompareResultFiles(reference.output_path, o.output_path), "");
  // So is one that cannot be read (a damaged file, another build's format).
  ASSERT_EQ(Attempt(job, o, 2, &steps).status().code(), StatusCode::kUnavailable);
  {
    std::ofstream damaged(o.work_dir + "/stage.bin", std::ios::binary | std::ios::trunc);
    damaged << "GDLABS01 and then nothing a checkpoint holds";
  }
  r = RunLabJob(job, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->resumed_stage.empty());
  EXPECT_NE(r->refused_checkpoint.find("cannot be read"), std::string::npos)
      << r->refused_checkpoint;
  EXPECT_EQ(graindem::testing::CompareResultFiles(reference.output_path, o.output_path), "");
  // Another spec's work folder is cleared (ClaimWorkDir): the job runs from step 0.
  ASSERT_EQ(Attempt(job, o, 2, &steps).status().code(), StatusCode::kUnavailable);
  o.spec_digest = "another-digest";
  r = RunLabJob(job, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->resumed_stage.empty());
}

// A kept specimen that cannot be read back (a damaged disk) is made again; the shear stage then
// goes on from its own checkpoint (the specimen made again is the same), to the same result.
TEST_F(LabResume, AKeptSpecimenThatCannotBeReadIsMadeAgain) {
  const LabJob job = LabJobOfJson("{\"shear_test\": {\"specimen\": {" + kBox +
                                  "}, \"shear\": {\"max_shear_ratio\": 0.01}}}");
  LabJobOptions reference = Options("reference");
  ASSERT_TRUE(RunLabJob(job, reference).ok());
  const LabJobOptions o = Options("damaged");
  std::vector<std::int64_t> steps;
  // Consolidation takes about 180 checkpoints: stopped after 220, the job is shearing.
  ASSERT_EQ(Attempt(job, o, 220, &steps).status().code(), StatusCode::kUnavailable);
  StatusOr<LabStageCheckpoint> c = ReadLabStageCheckpoint(o.work_dir + "/stage.bin");
  ASSERT_TRUE(c.ok()) << c.status().message();
  ASSERT_EQ(c->stage, LabStage::kShear);
  ASSERT_TRUE(fs::exists(o.work_dir + "/specimen.h5.done"));
  std::ofstream(o.work_dir + "/specimen.h5", std::ios::binary | std::ios::trunc) << "not HDF5";
  StatusOr<LabJobSummary> r = RunLabJob(job, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->resumed_after_specimen);
  EXPECT_EQ(r->resumed_stage, "shear");
  EXPECT_NE(r->refused_checkpoint.find("kept specimen cannot be read"), std::string::npos)
      << r->refused_checkpoint;
  EXPECT_EQ(graindem::testing::CompareResultFiles(reference.output_path, o.output_path), "");
}

}  // namespace
}  // namespace graindem::jobs
