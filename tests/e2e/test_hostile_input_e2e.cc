// End to end, as an operator would try it: requests that used to crash, stall or mislead
// graindemd (non-finite numbers, unbounded lists, a read limit that overflows, a job that takes
// the server down at every attempt) against a real server process. After each, the server must
// still answer and run an ordinary job.
#include <gtest/gtest.h>
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "tests/e2e/server_process.h"
#include "tests/server/sphere_drop_scene.h"
#include "tests/support/test_dir.h"

namespace graindem::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

class HostileInputE2E : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = FreshTestDir("graindem_hostile_"); }
  void TearDown() override {
    server_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }
  void StartServer(std::vector<std::string> args = {}) {
    server_ = std::make_unique<ServerProcess>((dir_ / "data").string(), std::move(args));
    ASSERT_TRUE(server_->Start()) << server_->log();
  }
  static v1::Scene DropScene(int spheres, double duration_s) {
    SphereDropOptions o;
    o.spheres = spheres;
    o.duration_s = duration_s;
    v1::Scene scene;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(SphereDropSceneJson(o), &scene).ok());
    return scene;
  }
  grpc::Status Submit(const v1::Scene& scene, v1::Job* job) {
    v1::SubmitJobRequest req;
    *req.mutable_spec()->mutable_scene() = scene;
    grpc::ClientContext ctx;
    return server_->Jobs()->SubmitJob(&ctx, req, job);
  }
  v1::Job WaitUntil(const std::string& name, v1::JobState state, double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    v1::Job job;
    do {
      grpc::ClientContext ctx;
      v1::GetJobRequest req;
      req.set_name(name);
      EXPECT_TRUE(server_->Jobs()->GetJob(&ctx, req, &job).ok());
      if (job.state() == state) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } while (Clock::now() < deadline);
    return job;
  }
  // Starts a server with `args` and submits a scene that runs far longer than a test: its name
  // and the path of its record on disk.
  void StartWithALongJob(const std::vector<std::string>& args, std::string* name,
                         fs::path* record) {
    StartServer(args);
    v1::Job job;
    ASSERT_TRUE(Submit(DropScene(200, 5.0), &job).ok());
    *name = job.name();
    *record = dir_ / "data" / "jobs" / name->substr(5) / "job.pb";
  }

  // Waits until attempt `attempt` of the job runs and is on disk (before that, the server had not
  // started it, and a kill would not count as the attempt's end).
  void WaitUntilAttemptIsStored(const std::string& name, const fs::path& record, int attempt) {
    const v1::Job job = WaitUntil(name, v1::RUNNING, 20.0);
    ASSERT_EQ(job.state(), v1::RUNNING) << server_->log();
    ASSERT_EQ(job.attempts(), attempt);
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    v1::Job stored;
    do {
      std::ifstream in(record, std::ios::binary);
      stored.ParseFromIstream(&in);
      if (stored.attempts() == attempt && stored.state() == v1::RUNNING) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    } while (Clock::now() < deadline);
    ASSERT_EQ(stored.attempts(), attempt);
  }

  // Ends attempts `first` … `last` of the job, each once it runs and is on disk, with a drain
  // (SIGTERM: the server checkpoints and stops) or a kill (SIGKILL: a crash as the server sees
  // it), and starts the server again after each.
  enum class End { kDrain, kKill };
  void EndAttempts(const std::vector<std::string>& args, const std::string& name,
                   const fs::path& record, int first, int last, End end) {
    for (int attempt = first; attempt <= last; ++attempt) {
      ASSERT_NO_FATAL_FAILURE(WaitUntilAttemptIsStored(name, record, attempt));
      if (end == End::kDrain) {
        ASSERT_EQ(server_->Terminate(), 0) << server_->log();
      } else {
        server_->Kill();
      }
      StartServer(args);
    }
  }

  // The server still takes and finishes an ordinary job.
  void ExpectStillServing() {
    v1::Job job;
    ASSERT_TRUE(Submit(DropScene(8, 0.005), &job).ok()) << server_->log();
    EXPECT_EQ(WaitUntil(job.name(), v1::SUCCEEDED, 20.0).state(), v1::SUCCEEDED)
        << server_->log();
  }

  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
};

void ExpectRefused(grpc::Status s, const std::string& field) {
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field << ": " << s.error_message();
  EXPECT_NE(s.error_message().find(field), std::string::npos) << s.error_message();
}

TEST_F(HostileInputE2E, NonFiniteAndOutOfRangeNumbersAreRefusedNamingTheField) {
  StartServer();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  v1::Job job;
  v1::Scene s = DropScene(8, 0.005);
  s.set_neighbor_skin_m(nan);  // once aborted graindemd in the neighbour grid, at every restart
  ExpectRefused(Submit(s, &job), "neighbor_skin_m");
  s.set_neighbor_skin_m(1.0);  // every sphere listed with every other
  ExpectRefused(Submit(s, &job), "neighbor_skin_m");
  s.set_neighbor_skin_m(0.0);
  s.set_max_speed_m_s(nan);
  ExpectRefused(Submit(s, &job), "max_speed_m_s");
  s.set_max_speed_m_s(inf);
  ExpectRefused(Submit(s, &job), "max_speed_m_s");
  s.set_max_speed_m_s(0.0);
  s.mutable_output()->set_timeseries_interval_s(nan);  // a record every step
  ExpectRefused(Submit(s, &job), "output.timeseries_interval_s");
  s.mutable_output()->set_timeseries_interval_s(0.0);
  s.mutable_output()->set_trajectory_interval_s(-inf);
  ExpectRefused(Submit(s, &job), "output.trajectory_interval_s");
  s.mutable_output()->set_trajectory_interval_s(0.0);
  s.set_duration_s(1e300);  // the refusal prints the step count, not −2^63
  grpc::Status st = Submit(s, &job);
  ExpectRefused(st, "duration_s");
  EXPECT_EQ(st.error_message().find("-9223372036854775808"), std::string::npos);
  ExpectStillServing();
}

TEST_F(HostileInputE2E, ListSizesAndMemberSpheresAreBoundedBeforeAnythingIsBuilt) {
  StartServer({"--max-bodies", "1000", "--max-spheres", "2000"});
  v1::Job job;
  v1::Scene s = DropScene(8, 0.005);
  const v1::Material material = s.materials(0);
  for (int i = 0; i < 300; ++i) {  // 40 000 of these once asked for a 77 GB pair table
    v1::Material* m = s.add_materials();
    *m = material;
    m->set_name(std::to_string(i) + "m");
  }
  ExpectRefused(Submit(s, &job), "materials");

  // 100 clumps of 30 members: 100 bodies (within 1000), 3008 member spheres (above 2000).
  s = DropScene(8, 0.005);
  v1::ClumpType* type = s.add_clump_types();
  type->set_name("rod");
  for (int k = 0; k < 30; ++k) {
    v1::ClumpMember* m = type->add_members();
    m->mutable_offset_m()->set_x(1e-5 * (k - 15));
    m->set_radius_m(1e-4);
  }
  type->set_mass_kg(1e-6);
  type->set_volume_m3(4e-10);
  type->mutable_principal_inertia_kg_m2()->set_x(4e-15);
  type->mutable_principal_inertia_kg_m2()->set_y(5e-15);
  type->mutable_principal_inertia_kg_m2()->set_z(5e-15);
  for (int c = 0; c < 100; ++c) {
    v1::Clump* clump = s.add_clumps();
    clump->set_type("rod");
    clump->mutable_position_m()->set_x(1e-3 * (c % 10));
    clump->mutable_position_m()->set_y(1e-3 * (c / 10));
    clump->mutable_position_m()->set_z(5e-3);
  }
  ExpectRefused(Submit(s, &job), "member spheres");
  ExpectStillServing();
}

TEST_F(HostileInputE2E, AHugeReadLimitReadsToTheEndOfTheFile) {
  StartServer();
  v1::Job job;
  ASSERT_TRUE(Submit(DropScene(8, 0.005), &job).ok());
  job = WaitUntil(job.name(), v1::SUCCEEDED, 20.0);
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << server_->log();
  const std::int64_t total = job.result().size_bytes();
  ASSERT_GT(total, 100);
  grpc::ClientContext ctx;
  v1::ReadResultRequest read;
  read.set_name(job.name());
  read.set_read_offset(100);
  read.set_read_limit(std::numeric_limits<std::int64_t>::max());  // offset + limit overflows
  auto reader = server_->Jobs()->ReadResult(&ctx, read);
  v1::ReadResultResponse chunk;
  std::int64_t received = 0;
  while (reader->Read(&chunk)) received += static_cast<std::int64_t>(chunk.data().size());
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(received, total - 100);
}

TEST_F(HostileInputE2E, AJobThatTakesTheServerDownAtEveryAttemptIsQuarantined) {
  // Two attempts, each ended by SIGKILL while the job runs (a crash as the server sees it);
  // at the next start the job is FAILED with the reason instead of being run a third time.
  const std::vector<std::string> args = {"--max-attempts", "2", "--checkpoint-interval", "60"};
  std::string name;
  fs::path record;
  ASSERT_NO_FATAL_FAILURE(StartWithALongJob(args, &name, &record));
  ASSERT_NO_FATAL_FAILURE(EndAttempts(args, name, record, 1, 2, End::kKill));
  const v1::Job job = WaitUntil(name, v1::FAILED, 5.0);
  EXPECT_EQ(job.state(), v1::FAILED) << server_->log();
  EXPECT_EQ(job.attempts(), 2);
  EXPECT_NE(job.error().message().find("quarantined"), std::string::npos) << job.error().message();
  EXPECT_NE(server_->log().find("quarantined"), std::string::npos);
  ExpectStillServing();
  // It stays FAILED across a further restart.
  server_->Kill();
  StartServer(args);
  EXPECT_EQ(WaitUntil(name, v1::FAILED, 1.0).state(), v1::FAILED);
}

TEST_F(HostileInputE2E, DrainsBetweenCrashesDoNotCountTowardsTheQuarantine) {
  // A long job resumed across planned restarts (SIGTERM drains) and then one crash: with
  // --max-attempts 2 it is run again, since only one attempt since the last drain crashed.
  const std::vector<std::string> args = {"--max-attempts", "2", "--checkpoint-interval", "60"};
  std::string name;
  fs::path record;
  ASSERT_NO_FATAL_FAILURE(StartWithALongJob(args, &name, &record));
  ASSERT_NO_FATAL_FAILURE(EndAttempts(args, name, record, 1, 2, End::kDrain));
  ASSERT_NO_FATAL_FAILURE(EndAttempts(args, name, record, 3, 3, End::kKill));
  ASSERT_NO_FATAL_FAILURE(WaitUntilAttemptIsStored(name, record, 4));
  EXPECT_EQ(server_->log().find("quarantined"), std::string::npos) << server_->log();
}

TEST_F(HostileInputE2E, AnUnreadableJobRecordIsSetAsideAndItsIdNeverResumesItsCheckpoint) {
  StartServer();
  v1::Job job;
  v1::SubmitJobRequest req;
  *req.mutable_spec()->mutable_scene() = DropScene(8, 0.005);
  req.set_job_id("jobs/reused-id");
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(server_->Jobs()->SubmitJob(&ctx, req, &job).ok());
  }
  ASSERT_EQ(WaitUntil(job.name(), v1::SUCCEEDED, 20.0).state(), v1::SUCCEEDED);
  server_->Kill();
  // The record is damaged on disk (a stray checkpoint stays beside it), and another folder
  // has no record at all.
  const fs::path jobs = dir_ / "data" / "jobs";
  std::ofstream(jobs / "reused-id" / "job.pb", std::ios::trunc) << "not a protobuf record";
  fs::create_directories(jobs / "reused-id" / "work");
  std::ofstream(jobs / "reused-id" / "work" / "checkpoint.bin") << "old state";
  fs::create_directories(jobs / "no-record" / "work");
  StartServer();
  EXPECT_NE(server_->log().find("jobs/reused-id"), std::string::npos) << server_->log();
  EXPECT_TRUE(fs::exists(dir_ / "data" / "quarantine"));
  EXPECT_FALSE(fs::exists(jobs / "reused-id"));
  // The id is free again, and the new job runs its own scene from its start.
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(server_->Jobs()->SubmitJob(&ctx, req, &job).ok()) << server_->log();
  }
  job = WaitUntil(job.name(), v1::SUCCEEDED, 20.0);
  EXPECT_EQ(job.state(), v1::SUCCEEDED);
  EXPECT_EQ(job.attempts(), 1);
  EXPECT_EQ(job.checkpoint_step(), 0);
  EXPECT_FALSE(fs::exists(jobs / "no-record"));
  ExpectStillServing();
}

TEST_F(HostileInputE2E, LaboratoryJobsBeyondTheStepLimitAreRefusedAtOnce) {
  StartServer({"--max-steps", "10000000"});
  auto submit = [&](const v1::JobSpec& spec) {
    v1::SubmitJobRequest req;
    *req.mutable_spec() = spec;
    grpc::ClientContext ctx;
    v1::Job job;
    return server_->Jobs()->SubmitJob(&ctx, req, &job);
  };
  v1::JobSpec spec;
  v1::ShearTestSpec* test = spec.mutable_shear_test();
  test->mutable_specimen()->set_particle_count(50);
  test->mutable_shear()->set_shear_velocity_m_s(1e-300);  // once ran for ever
  grpc::Status s = submit(spec);
  ExpectRefused(s, "spec.shear_test.shear.shear_velocity_m_s");
  EXPECT_NE(s.error_message().find("limit of 10000000"), std::string::npos) << s.error_message();
  test->mutable_shear()->set_shear_velocity_m_s(0.0);
  test->mutable_specimen()->set_max_time_s(1e6);
  ExpectRefused(submit(spec), "consolidation.max_time_s");
  test->mutable_specimen()->set_max_time_s(0.0);
  for (int i = 0; i < 65; ++i) test->mutable_shear()->add_snapshot_ratios(0.001 * i);
  ExpectRefused(submit(spec), "snapshot_ratios");
  ExpectStillServing();
}

}  // namespace
}  // namespace graindem::testing
