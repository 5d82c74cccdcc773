// The job runner against a World stepped by hand, and checkpoint / resume: a run interrupted
// at any point and resumed from its checkpoint gives the same datasets, bit for bit, as an
// uninterrupted run.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/io/h5.h"
#include "engine/scenes/scene.h"
#include "server/jobs/checkpoint_file.h"
#include "server/jobs/scene_from_proto.h"
#include "server/jobs/scene_job_runner.h"
#include "tests/server/hdf5_compare.h"
#include "tests/server/sphere_drop_scene.h"
#include "tests/support/test_dir.h"

namespace graindem::jobs {
namespace {

namespace fs = std::filesystem;

class SceneJobRunner : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = graindem::testing::FreshTestDir("graindem_runner_");
    testing::SphereDropOptions o;
    o.spheres = 60;
    o.duration_s = 0.03;
    o.trajectory_interval_s = 0.004;
    json_ = testing::SphereDropSceneJson(o);
    auto proto = ParseSceneJson(json_);
    ASSERT_TRUE(proto.ok()) << proto.status().message();
    auto scene = SceneFromProto(proto.value());
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    scene_ = scene.value();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  std::string json_;
  SceneDescription scene_;
};

TEST_F(SceneJobRunner, EndsInTheStateOfTheWorldSteppedByHand) {
  SceneJobOptions job;
  job.output_path = Path("job.h5");
  job.scene_json = json_;
  auto run = RunSceneJob(scene_, job);
  ASSERT_TRUE(run.ok()) << run.status().message();

  auto world = BuildWorld(scene_);
  ASSERT_TRUE(world.ok());
  const auto dt = ChooseTimeStep(scene_);
  ASSERT_TRUE(dt.ok());
  const auto steps = std::llround(scene_.duration / dt->time_step);
  EXPECT_EQ(run->summary.steps, steps);
  for (long long i = 0; i < steps; ++i) ASSERT_TRUE(world->Step().ok());
  EXPECT_EQ(run->summary.kinetic_energy_final,
            world->TranslationalKineticEnergy() + world->RotationalKineticEnergy());

  H5::H5File file(job.output_path, H5F_ACC_RDONLY);
  std::vector<hsize_t> dims;
  const auto pos = h5::ReadDoubles(file, "/trajectory/position_m", &dims);
  ASSERT_EQ(dims.size(), 3u);
  const size_t last = (dims[0] - 1) * dims[1] * 3;
  for (Index b = 0; b < world->bodies().size(); ++b) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(pos[last + 3 * static_cast<size_t>(b) + k], world->bodies().position[b][k]);
    }
  }
}

TEST_F(SceneJobRunner, InterruptedAndResumedRunsEqualAnUninterruptedOne) {
  SceneJobOptions plain;
  plain.output_path = Path("plain.h5");
  plain.scene_json = json_;
  auto reference = RunSceneJob(scene_, plain);
  ASSERT_TRUE(reference.ok()) << reference.status().message();
  const std::int64_t total = reference->summary.steps;

  // Interrupt three times at different points, each time resuming from the checkpoint; the
  // last attempt also checkpoints every 100 steps so the result is joined from many segments.
  SceneJobOptions job;
  job.output_path = Path("resumed.h5");
  job.scene_json = json_;
  job.work_dir = Path("work");
  job.checkpoint_interval_s = 0.0;
  job.progress_interval_s = 0.0;
  std::atomic<bool> interrupt{false};
  job.interrupt = &interrupt;
  std::int64_t stop_at = 0;
  job.progress = [&](const World& w, const SceneJobProgress&) {
    if (w.step_count() >= stop_at) interrupt = true;
  };
  for (double fraction : {0.2, 0.45, 0.7}) {
    interrupt = false;
    stop_at = static_cast<std::int64_t>(fraction * static_cast<double>(total));
    auto r = RunSceneJob(scene_, job);
    ASSERT_FALSE(r.ok());
    ASSERT_EQ(r.status().code(), StatusCode::kUnavailable) << r.status().message();
    auto saved = ReadCheckpointFile(CheckpointPath(job.work_dir));
    ASSERT_TRUE(saved.ok()) << saved.status().message();
    EXPECT_GE(saved->state.step, stop_at);
    EXPECT_FALSE(fs::exists(job.output_path));
  }
  interrupt = false;
  stop_at = total + 1;
  job.checkpoint_interval_s = 1e-9;
  auto resumed = RunSceneJob(scene_, job);
  ASSERT_TRUE(resumed.ok()) << resumed.status().message();
  EXPECT_TRUE(resumed->resumed);
  EXPECT_GT(resumed->resumed_from_step, 0);
  EXPECT_EQ(resumed->summary.steps, total);
  EXPECT_EQ(resumed->summary.kinetic_energy_final, reference->summary.kinetic_energy_final);
  EXPECT_EQ(resumed->summary.kinetic_energy_initial, reference->summary.kinetic_energy_initial);
  EXPECT_TRUE(fs::exists(SegmentPath(job.work_dir, 5)));
  EXPECT_EQ(testing::CompareResultFiles(plain.output_path, job.output_path), "");
}

// A world of clumps carries its bodies' angular momentum from step to step: the checkpoint
// holds it (format 03), so a clump scene resumes too, bit for bit.
TEST_F(SceneJobRunner, AClumpSceneInterruptedAndResumedGivesTheUninterruptedDatasets) {
  std::string json;
  auto scene = LoadSceneFile(std::string(GRAINDEM_SOURCE_DIR) + "/docs/examples/clump_drop.json", &json);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  SceneJobOptions plain;
  plain.output_path = Path("plain.h5");
  plain.scene_json = json;
  auto reference = RunSceneJob(scene.value(), plain);
  ASSERT_TRUE(reference.ok()) << reference.status().message();

  SceneJobOptions job;
  job.output_path = Path("resumed.h5");
  job.scene_json = json;
  job.work_dir = Path("work");
  job.checkpoint_interval_s = 0.0;
  job.progress_interval_s = 0.0;
  std::atomic<bool> interrupt{false};
  job.interrupt = &interrupt;
  const std::int64_t stop_at = reference->summary.steps / 2;
  job.progress = [&](const World& w, const SceneJobProgress&) {
    if (w.step_count() >= stop_at) interrupt = true;
  };
  auto first = RunSceneJob(scene.value(), job);
  ASSERT_EQ(first.status().code(), StatusCode::kUnavailable) << first.status().message();
  auto saved = ReadCheckpointFile(CheckpointPath(job.work_dir));
  ASSERT_TRUE(saved.ok()) << saved.status().message();
  EXPECT_FALSE(saved->state.angular_momentum.empty());
  interrupt = false;
  job.interrupt = nullptr;
  auto resumed = RunSceneJob(scene.value(), job);
  ASSERT_TRUE(resumed.ok()) << resumed.status().message();
  EXPECT_TRUE(resumed->resumed);
  EXPECT_GE(resumed->resumed_from_step, stop_at);
  EXPECT_EQ(testing::CompareResultFiles(plain.output_path, job.output_path), "");
}

TEST_F(SceneJobRunner, ACheckpointOfAnotherJobOrSpecIsRefusedAndTheRunStartsOver) {
  SceneJobOptions plain;
  plain.output_path = Path("plain.h5");
  plain.scene_json = json_;
  auto reference = RunSceneJob(scene_, plain);
  ASSERT_TRUE(reference.ok()) << reference.status().message();

  SceneJobOptions job;
  job.scene_json = json_;
  job.work_dir = Path("work");
  job.job_id = "jobs/first";
  job.spec_digest = "digest-of-the-first-spec";
  job.checkpoint_interval_s = 0.0;
  job.progress_interval_s = 0.0;
  std::atomic<bool> interrupt{false};
  job.interrupt = &interrupt;
  job.progress = [&](const World& w, const SceneJobProgress& p) {
    if (w.step_count() >= p.total_steps / 2) interrupt = true;
  };
  for (const auto& [id, digest] : {std::pair<std::string, std::string>{"jobs/second", job.spec_digest},
                                   {"jobs/first", "digest-of-another-spec"}}) {
    interrupt = false;
    job.job_id = "jobs/first";
    job.spec_digest = "digest-of-the-first-spec";
    job.output_path = Path("first.h5");
    ASSERT_EQ(RunSceneJob(scene_, job).status().code(), StatusCode::kUnavailable);
    auto saved = ReadCheckpointFile(CheckpointPath(job.work_dir));
    ASSERT_TRUE(saved.ok());
    EXPECT_EQ(saved->job_id, "jobs/first");
    EXPECT_EQ(saved->spec_digest, "digest-of-the-first-spec");
    // The same folder offered to another job id, or to the same id with another spec.
    SceneJobOptions other = job;
    other.interrupt = nullptr;
    other.progress = nullptr;
    other.job_id = id;
    other.spec_digest = digest;
    other.output_path = Path("other.h5");
    auto r = RunSceneJob(scene_, other);
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_FALSE(r->resumed);
    EXPECT_NE(r->refused_checkpoint.find(id == "jobs/second" ? "jobs/first" : "another spec"),
              std::string::npos)
        << r->refused_checkpoint;
    EXPECT_EQ(r->summary.kinetic_energy_final, reference->summary.kinetic_energy_final);
    fs::remove_all(job.work_dir);
  }
  // A checkpoint that cannot be read (another build's format, a damaged disk) is no start
  // either: discarded, and the run from step 0 gives the uninterrupted result.
  interrupt = false;
  job.output_path = Path("first.h5");
  ASSERT_EQ(RunSceneJob(scene_, job).status().code(), StatusCode::kUnavailable);
  std::ofstream(CheckpointPath(job.work_dir), std::ios::binary | std::ios::trunc) << "GDCKPT02";
  job.interrupt = nullptr;
  auto r = RunSceneJob(scene_, job);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->resumed);
  EXPECT_NE(r->refused_checkpoint.find("cannot be read"), std::string::npos) << r->refused_checkpoint;
  EXPECT_EQ(testing::CompareResultFiles(plain.output_path, job.output_path), "");
}

TEST_F(SceneJobRunner, CancelledRunLeavesNoResult) {
  SceneJobOptions job;
  job.output_path = Path("cancelled.h5");
  job.scene_json = json_;
  std::atomic<bool> cancel{false};
  job.cancel = &cancel;
  job.progress_interval_s = 0.0;
  job.progress = [&](const World& w, const SceneJobProgress& p) {
    if (w.step_count() > p.total_steps / 3) cancel = true;
  };
  auto r = RunSceneJob(scene_, job);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  EXPECT_FALSE(fs::exists(job.output_path));
  EXPECT_FALSE(fs::exists(job.output_path + ".tmp"));
}

TEST(CheckpointFile, RoundTripsBitForBitAndRejectsTornFiles) {
  Checkpoint c;
  c.segments_committed = 3;
  c.compute_seconds = 1.25;
  c.kinetic_energy_initial = 1e-7;
  c.state.time = 0.1 / 3.0;
  c.state.step = 12345;
  c.state.position = {Vec3(1.0 / 3.0, 2e-300, -0.0)};
  c.state.velocity = {Vec3(1, 2, 3)};
  c.state.angular_velocity = {Vec3(4, 5, 6)};
  c.state.force = {Vec3(7, 8, 9)};
  c.state.torque = {Vec3(10, 11, 12)};
  c.state.orientation = {Quat(0.5, 0.5, -0.5, 0.5)};
  c.state.pair_i = {0};
  c.state.pair_j = {1};
  c.state.pair_shear = {Vec3(1e-9, 0, 0)};
  const std::string bytes = SerializeCheckpoint(c);
  auto back = ParseCheckpoint(bytes);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->segments_committed, 3);
  EXPECT_EQ(back->state.step, 12345);
  EXPECT_EQ(back->state.time, c.state.time);
  EXPECT_EQ(back->state.position[0], c.state.position[0]);
  EXPECT_EQ(back->state.orientation[0].coeffs(), c.state.orientation[0].coeffs());
  EXPECT_EQ(back->state.pair_shear[0], c.state.pair_shear[0]);
  for (size_t cut : {size_t{0}, size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    auto torn = ParseCheckpoint(bytes.substr(0, cut));
    ASSERT_FALSE(torn.ok());
    EXPECT_EQ(torn.status().code(), StatusCode::kDataLoss);
  }
}

}  // namespace
}  // namespace graindem::jobs
