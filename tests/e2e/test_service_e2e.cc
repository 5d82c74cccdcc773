// End to end: a real graindemd on a free loopback port, driven by the real graindem client
// and by gRPC stubs. Scenes are tens to hundreds of spheres over short simulated times.
#include <gtest/gtest.h>
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/io/h5.h"
#include "tests/e2e/server_process.h"
#include "tests/server/hdf5_compare.h"
#include "tests/server/sphere_drop_scene.h"
#include "tests/support/job_polling.h"
#include "tests/support/test_dir.h"

namespace graindem::testing {
namespace {

namespace fs = std::filesystem;

bool IsDone(const v1::Job& j) {
  return j.state() == v1::SUCCEEDED || j.state() == v1::FAILED || j.state() == v1::CANCELLED;
}

class ServiceE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshTestDir("graindem_e2e_");
  }
  void TearDown() override {
    server_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string WriteScene(const std::string& name, int spheres, double duration_s) {
    SphereDropOptions o;
    o.spheres = spheres;
    o.duration_s = duration_s;
    std::ofstream(Path(name)) << SphereDropSceneJson(o);
    return Path(name);
  }
  void StartServer(std::vector<std::string> args = {}) {
    server_ = std::make_unique<ServerProcess>(Path("data"), std::move(args));
    ASSERT_TRUE(server_->Start()) << server_->log();
  }
  std::string Server() const { return " --server " + server_->address(); }
  std::string Submit(const std::string& scene, const std::string& extra = "") {
    const CliResult r = RunClient("submit " + scene + Server() + " --json" + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto at = r.output.find("\"name\":\"jobs/");
    if (at == std::string::npos) return "";
    const auto begin = at + 8;
    return r.output.substr(begin, r.output.find('"', begin) - begin);
  }
  v1::Job Get(const std::string& name) { return GetJob(*server_->Jobs(), name); }
  // Polls until `done(job)` (every 10 ms, at most `seconds`).
  template <class Pred>
  v1::Job WaitFor(const std::string& name, Pred done, double seconds = 20.0) {
    return WaitForJob(*server_->Jobs(), name, done, seconds);
  }
  std::string LocalRun(const std::string& scene) {
    const std::string out = Path("local.h5");
    const CliResult r = RunClient("run --local " + scene + " -o " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return out;
  }

  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
};

TEST_F(ServiceE2E, SubmitWatchFetchGivesTheDatasetsOfALocalRun) {
  StartServer();
  const std::string scene = WriteScene("scene.json", 60, 0.03);
  const CliResult submitted = RunClient("submit " + scene + Server() + " --watch");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  EXPECT_NE(submitted.output.find("SUCCEEDED"), std::string::npos) << submitted.output;
  EXPECT_NE(submitted.output.find("fraction 1.000"), std::string::npos) << submitted.output;
  const std::string name = submitted.output.substr(0, submitted.output.find(' '));
  const CliResult fetched = RunClient("fetch " + name + " -o " + Path("server.h5") + Server());
  ASSERT_EQ(fetched.exit_code, 0) << fetched.output;
  EXPECT_NE(fetched.output.find("verified"), std::string::npos);
  EXPECT_EQ(CompareResultFiles(LocalRun(scene), Path("server.h5")), "");
  const CliResult status = RunClient("status " + name + Server());
  EXPECT_EQ(status.exit_code, 0);
  EXPECT_NE(status.output.find("SUCCEEDED"), std::string::npos) << status.output;
}

TEST_F(ServiceE2E, KilledMidJobResumesFromItsCheckpointWithTheSameResults) {
  StartServer({"--checkpoint-interval", "0.1"});
  const std::string scene = WriteScene("long.json", 200, 0.4);
  const std::string name = Submit(scene);
  const v1::Job before = WaitFor(name, [](const v1::Job& j) { return j.checkpoint_step() > 0; });
  ASSERT_GT(before.checkpoint_step(), 0) << server_->log();
  ASSERT_EQ(before.state(), v1::RUNNING);
  server_->Kill();

  StartServer({"--checkpoint-interval", "0.1"});
  const v1::Job after =
      WaitFor(name, [](const v1::Job& j) { return j.state() == v1::SUCCEEDED; }, 30.0);
  ASSERT_EQ(after.state(), v1::SUCCEEDED) << server_->log();
  EXPECT_EQ(after.attempts(), 2);
  EXPECT_NE(server_->log().find("resumes from step"), std::string::npos);
  const CliResult fetched = RunClient("fetch " + name + " -o " + Path("server.h5") + Server());
  ASSERT_EQ(fetched.exit_code, 0) << fetched.output;
  EXPECT_EQ(CompareResultFiles(LocalRun(scene), Path("server.h5")), "");
}

TEST_F(ServiceE2E, SigtermDrainsAndTheJobFinishesAfterTheRestart) {
  StartServer({"--checkpoint-interval", "100"});
  const std::string scene = WriteScene("long.json", 200, 0.4);
  const std::string name = Submit(scene);
  ASSERT_GT(WaitFor(name, [](const v1::Job& j) { return j.progress().step() > 0; })
                .progress()
                .step(),
            0);
  EXPECT_EQ(server_->Terminate(), 0);
  StartServer();
  const v1::Job resumed = Get(name);
  EXPECT_GT(resumed.checkpoint_step(), 0);  // written by the drain
  const v1::Job done =
      WaitFor(name, [](const v1::Job& j) { return j.state() == v1::SUCCEEDED; }, 30.0);
  ASSERT_EQ(done.state(), v1::SUCCEEDED) << server_->log();
  ASSERT_EQ(RunClient("fetch " + name + " -o " + Path("server.h5") + Server()).exit_code, 0);
  EXPECT_EQ(CompareResultFiles(LocalRun(scene), Path("server.h5")), "");
}

TEST_F(ServiceE2E, CancelStopsARunningJob) {
  StartServer();
  const std::string name = Submit(WriteScene("long.json", 200, 2.0));
  WaitFor(name, [](const v1::Job& j) { return j.progress().step() > 0; });
  const CliResult cancel = RunClient("cancel " + name + Server());
  EXPECT_EQ(cancel.exit_code, 0) << cancel.output;
  const CliResult watch = RunClient("watch " + name + Server());
  EXPECT_EQ(watch.exit_code, 5) << watch.output;  // CANCELLED
  const v1::Job job = Get(name);
  EXPECT_EQ(job.state(), v1::CANCELLED);
  EXPECT_EQ(job.error().code(), 1);
  EXPECT_LT(job.progress().fraction(), 1.0);
  EXPECT_EQ(RunClient("cancel " + name + Server()).exit_code, 4);  // already ended
  EXPECT_EQ(RunClient("fetch " + name + " -o " + Path("x.h5") + Server()).exit_code, 4);
}

TEST_F(ServiceE2E, BrokenDownloadResumesAndBadOffsetsAreOutOfRange) {
  StartServer({"--read-chunk-bytes", "4096"});
  const std::string name = Submit(WriteScene("scene.json", 60, 0.03), " --watch");
  const std::string out = Path("result.h5");
  const CliResult part = RunClient("fetch " + name + " -o " + out + " --max-bytes 10000" + Server());
  ASSERT_EQ(part.exit_code, 0) << part.output;
  ASSERT_TRUE(fs::exists(out + ".part"));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(fs::file_size(out + ".part"), 10000u);
  const CliResult rest = RunClient("fetch " + name + " -o " + out + Server());
  ASSERT_EQ(rest.exit_code, 0) << rest.output;
  EXPECT_NE(rest.output.find("resumed at 10000 bytes"), std::string::npos) << rest.output;
  const v1::Job job = Get(name);
  EXPECT_EQ(fs::file_size(out), static_cast<std::uintmax_t>(job.result().size_bytes()));

  grpc::ClientContext ctx;
  v1::ReadResultRequest req;
  req.set_name(name);
  req.set_read_offset(job.result().size_bytes() + 1);
  auto reader = server_->Jobs()->ReadResult(&ctx, req);
  v1::ReadResultResponse chunk;
  while (reader->Read(&chunk)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::OUT_OF_RANGE);
}

TEST_F(ServiceE2E, ResubmittingWithTheSameRequestIdReturnsTheSameJob) {
  StartServer();
  const std::string scene = WriteScene("scene.json", 60, 0.03);
  const std::string first = Submit(scene, " --request-id retry-1");
  const std::string second = Submit(scene, " --request-id retry-1");
  EXPECT_EQ(first, second);
  const std::string other = WriteScene("other.json", 61, 0.03);
  const CliResult clash = RunClient("submit " + other + Server() + " --request-id retry-1");
  EXPECT_EQ(clash.exit_code, 2) << clash.output;
  EXPECT_NE(clash.output.find("request_id"), std::string::npos);
  grpc::ClientContext ctx;
  v1::ListJobsRequest req;
  v1::ListJobsResponse resp;
  ASSERT_TRUE(server_->Jobs()->ListJobs(&ctx, req, &resp).ok());
  EXPECT_EQ(resp.total_size(), 1);
}

TEST_F(ServiceE2E, BadInputsGetTheRightStatusCodes) {
  StartServer({"--max-bodies", "100", "--queue-limit", "1"});
  auto stub = server_->Jobs();
  auto submit = [&](const v1::SubmitJobRequest& req) {
    grpc::ClientContext ctx;
    v1::Job job;
    return stub->SubmitJob(&ctx, req, &job);
  };
  v1::SubmitJobRequest req;
  grpc::Status s = submit(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("spec"), std::string::npos);

  SphereDropOptions o;
  o.spheres = 8;
  std::string json = SphereDropSceneJson(o);
  req.mutable_spec()->set_scene_json(json.replace(json.find("\"radius_m\": "), 12, "\"radius_m\": -"));
  s = submit(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("spec.scene_json: bodies[0].radius_m"), std::string::npos)
      << s.error_message();

  req.mutable_spec()->set_scene_json("{\"materials\": [], \"nonsense\": 1}");
  EXPECT_EQ(submit(req).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  o.spheres = 101;
  req.mutable_spec()->set_scene_json(SphereDropSceneJson(o));
  s = submit(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("limit of 100"), std::string::npos) << s.error_message();

  // Laboratory jobs: the problem-size limit, unknown templates and jobs, field ranges.
  req.mutable_spec()->mutable_specimen()->set_particle_count(101);
  s = submit(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("spec.specimen"), std::string::npos) << s.error_message();
  EXPECT_NE(s.error_message().find("limit of 100"), std::string::npos) << s.error_message();
  req.mutable_spec()->mutable_specimen()->set_particle_count(10);
  req.mutable_spec()->mutable_specimen()->add_template_names("templates/no-such-grain");
  s = submit(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(s.error_message().find("spec.specimen.template_names[0]"), std::string::npos)
      << s.error_message();
  req.mutable_spec()->mutable_specimen()->clear_template_names();
  req.mutable_spec()->mutable_specimen()->set_diameter_min_m(-1e-3);
  s = submit(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("spec.specimen.diameter_min_m"), std::string::npos)
      << s.error_message();
  req.mutable_spec()->mutable_specimen()->set_diameter_min_m(3e-3);  // above d_max = 2 mm
  s = submit(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("spec.specimen."), std::string::npos) << s.error_message();
  req.mutable_spec()->mutable_shear_test()->set_specimen_job("jobs/no-such-job");
  s = submit(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(s.error_message().find("spec.shear_test.specimen_job"), std::string::npos);
  req.mutable_spec()->mutable_shear_test()->mutable_shear()->set_max_shear_ratio(1.5);
  s = submit(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("spec.shear_test.shear.max_shear_ratio"), std::string::npos)
      << s.error_message();

  o.spheres = 8;
  req.mutable_spec()->set_scene_json(SphereDropSceneJson(o));
  req.set_request_id("../../etc");
  EXPECT_EQ(submit(req).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  req.clear_request_id();
  req.set_job_id("jobs/../../etc");
  EXPECT_EQ(submit(req).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  req.clear_job_id();

  for (const char* name : {"jobs/../x", "jobs/", "x", "jobs/UPPER", "jobs/a/b"}) {
    grpc::ClientContext ctx;
    v1::GetJobRequest get;
    get.set_name(name);
    v1::Job job;
    EXPECT_EQ(stub->GetJob(&ctx, get, &job).error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << name;
  }
  EXPECT_EQ(RunClient("status jobs/nope" + Server()).exit_code, 3);  // NOT_FOUND
  {
    grpc::ClientContext ctx;
    v1::ListJobsRequest list;
    list.set_page_token("garbage");
    v1::ListJobsResponse resp;
    EXPECT_EQ(stub->ListJobs(&ctx, list, &resp).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  {
    grpc::ClientContext ctx;
    v1::GetTemplateRequest get;
    get.set_name("templates/no-such-grain");
    v1::ShapeTemplate t;
    EXPECT_EQ(server_->Templates()->GetTemplate(&ctx, get, &t).error_code(),
              grpc::StatusCode::NOT_FOUND);
  }

  // One job runs, one waits; the third exceeds the queue limit of 1.
  o.spheres = 100;
  o.duration_s = 2.0;
  req.mutable_spec()->set_scene_json(SphereDropSceneJson(o));
  grpc::ClientContext c1, c2, c3;
  v1::Job running, queued, refused;
  ASSERT_TRUE(stub->SubmitJob(&c1, req, &running).ok());
  WaitFor(running.name(), [](const v1::Job& j) { return j.state() == v1::RUNNING; });
  ASSERT_TRUE(stub->SubmitJob(&c2, req, &queued).ok());
  EXPECT_EQ(stub->SubmitJob(&c3, req, &refused).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  {
    grpc::ClientContext ctx;
    v1::ReadResultRequest read;
    read.set_name(running.name());
    auto reader = stub->ReadResult(&ctx, read);
    v1::ReadResultResponse chunk;
    while (reader->Read(&chunk)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  }
  EXPECT_EQ(RunClient("cancel " + queued.name() + Server()).exit_code, 0);
  EXPECT_EQ(RunClient("cancel " + running.name() + Server()).exit_code, 0);
}

TEST_F(ServiceE2E, WithATokenUnauthenticatedCallsAreRefused) {
  std::ofstream(Path("token")) << "s3cret-token\n";
  StartServer({"--token-file", Path("token")});
  const std::string scene = WriteScene("scene.json", 20, 0.01);
  const CliResult anonymous = RunClient("submit " + scene + Server());
  EXPECT_EQ(anonymous.exit_code, 8) << anonymous.output;
  EXPECT_NE(anonymous.output.find("UNAUTHENTICATED"), std::string::npos);
  EXPECT_EQ(RunClient("list" + Server() + " --token wrong").exit_code, 8);
  {
    grpc::ClientContext ctx;
    v1::ListTemplatesRequest req;
    v1::ListTemplatesResponse resp;
    EXPECT_EQ(server_->Templates()->ListTemplates(&ctx, req, &resp).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
  }
  const CliResult allowed = RunClient("submit " + scene + Server() + " --token s3cret-token --watch");
  EXPECT_EQ(allowed.exit_code, 0) << allowed.output;
}

TEST_F(ServiceE2E, SeveralClientsAtOnceWhileAJobRuns) {
  StartServer({"--workers", "2"});
  const std::string name = Submit(WriteScene("long.json", 150, 0.3));
  const std::string small = WriteScene("small.json", 30, 0.02);
  std::atomic<int> failures{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 8; ++c) {
    clients.emplace_back([&, c] {
      auto stub = server_->Jobs();
      for (int k = 0; k < 25; ++k) {
        grpc::ClientContext ctx;
        if (c % 2 == 0) {
          v1::GetJobRequest req;
          req.set_name(name);
          v1::Job job;
          if (!stub->GetJob(&ctx, req, &job).ok()) ++failures;
        } else {
          v1::ListJobsRequest req;
          req.set_page_size(2);
          v1::ListJobsResponse resp;
          if (!stub->ListJobs(&ctx, req, &resp).ok()) ++failures;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
  }
  for (int s = 0; s < 3; ++s) {
    clients.emplace_back([&] {
      if (RunClient("submit " + small + Server() + " --watch").exit_code != 0) ++failures;
    });
  }
  const CliResult watch = RunClient("watch " + name + Server() + " --force-chains 0.05");
  for (std::thread& t : clients) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(watch.exit_code, 0) << watch.output;
  EXPECT_NE(watch.output.find("force chains at t ="), std::string::npos) << watch.output;

  // Pages of 2 cover all four jobs exactly once.
  auto stub = server_->Jobs();
  v1::ListJobsRequest req;
  req.set_page_size(2);
  std::set<std::string> seen;
  for (int page = 0; page < 10; ++page) {
    grpc::ClientContext ctx;
    v1::ListJobsResponse resp;
    ASSERT_TRUE(stub->ListJobs(&ctx, req, &resp).ok());
    for (const v1::Job& j : resp.jobs()) EXPECT_TRUE(seen.insert(j.name()).second);
    if (resp.next_page_token().empty()) break;
    req.set_page_token(resp.next_page_token());
  }
  EXPECT_EQ(seen.size(), 4u);
  req.Clear();
  req.add_states(v1::SUCCEEDED);
  grpc::ClientContext ctx;
  v1::ListJobsResponse done;
  ASSERT_TRUE(stub->ListJobs(&ctx, req, &done).ok());
  EXPECT_EQ(done.total_size(), 4);
}

// A small specimen (60 spheres of 1–2 mm in a 6 mm box, fast consolidation) and a short, fast
// shear test of it: seconds, yet every stage of the real jobs.
v1::SpecimenSpec SmallSpecimen() {
  v1::SpecimenSpec s;
  s.set_particle_count(60);
  s.mutable_box_size_m()->set_x(6e-3);
  s.mutable_box_size_m()->set_y(6e-3);
  s.mutable_box_size_m()->set_z(18e-3);
  s.set_target_stress_pa(20e3);
  s.set_rayleigh_fraction(0.2);
  s.set_wall_speed_m_s(0.2);
  s.set_max_time_s(0.5);
  s.set_seed(5);
  return s;
}

v1::ShearOptions FastShear() {
  v1::ShearOptions o;
  o.set_shear_velocity_m_s(0.05);
  o.set_max_shear_ratio(0.08);
  o.add_snapshot_ratios(0.0);
  o.add_snapshot_ratios(0.04);
  return o;
}

// The README's promise for laboratory jobs: a shear test of clumps run by graindemd and by
// `graindem run --local` (same job spec JSON, other thread count) gives the same datasets bit
// for bit. The clump template is made on the server first (a coarse one: 6 spheres), and the
// local run reads the server's template file.
TEST_F(ServiceE2E, ClumpShearTestOnTheServerGivesTheDatasetsOfALocalRun) {
  StartServer({"--engine-threads", "2"});
  {
    grpc::ClientContext ctx;
    v1::CreateTemplateRequest create;
    v1::TemplateBuildSpec* b = create.mutable_spec();
    b->set_template_id("coarse");
    b->mutable_virtual_sand()->set_count(1);
    b->mutable_clump()->set_max_spheres(6);
    b->mutable_clump()->set_mesh_level(3);
    v1::Job made;
    ASSERT_TRUE(server_->Templates()->CreateTemplate(&ctx, create, &made).ok());
    ASSERT_EQ(WaitFor(made.name(), IsDone, 60.0).state(), v1::SUCCEEDED);
  }
  v1::SubmitJobRequest req;
  v1::SpecimenSpec specimen = SmallSpecimen();
  specimen.set_particle_count(30);
  specimen.mutable_box_size_m()->set_x(8e-3);
  specimen.mutable_box_size_m()->set_y(8e-3);
  specimen.mutable_box_size_m()->set_z(30e-3);
  specimen.add_template_names("templates/coarse-001");
  *req.mutable_spec()->mutable_shear_test()->mutable_specimen() = specimen;
  *req.mutable_spec()->mutable_shear_test()->mutable_shear() = FastShear();
  req.mutable_spec()->mutable_shear_test()->mutable_shear()->set_max_shear_ratio(0.04);
  grpc::ClientContext ctx;
  v1::Job job;
  const grpc::Status submitted = server_->Jobs()->SubmitJob(&ctx, req, &job);
  ASSERT_TRUE(submitted.ok()) << submitted.error_message();
  job = WaitFor(job.name(), IsDone, 300.0);
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << job.error().message() << server_->log();
  ASSERT_EQ(RunClient("fetch " + job.name() + " -o " + Path("server.h5") + Server()).exit_code, 0);

  std::string json;
  ASSERT_TRUE(google::protobuf::util::MessageToJsonString(req.spec(), &json).ok());
  std::ofstream(Path("job.json")) << json;
  const CliResult local =
      RunClient("--threads 1 run --local " + Path("job.json") + " -o " + Path("local.h5") +
                " --templates " + Path("data/templates/coarse-001.h5"));
  ASSERT_EQ(local.exit_code, 0) << local.output;
  EXPECT_NE(local.output.find("peak friction angle"), std::string::npos) << local.output;
  EXPECT_EQ(CompareResultFiles(Path("local.h5"), Path("server.h5")), "");
  // The job spec errors of a local run name the field as the server's do.
  std::ofstream(Path("bad.json"))
      << R"({"shear_test": {"specimen": {"template_names": ["templates/no-such-grain"]}}})";
  const CliResult bad = RunClient("run --local " + Path("bad.json") + " -o " + Path("bad.h5"));
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find("spec.shear_test.specimen.template_names[0]"), std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(Path("bad.h5")));
}

TEST_F(ServiceE2E, ShearTestJobMakesItsSpecimenShearsItAndReportsFrictionAngles) {
  StartServer({"--progress-interval", "0.001"});
  v1::SubmitJobRequest req;
  *req.mutable_spec()->mutable_shear_test()->mutable_specimen() = SmallSpecimen();
  *req.mutable_spec()->mutable_shear_test()->mutable_shear() = FastShear();
  // Slow enough (~10^4 steps) for the 10 ms polls to see the shear stage.
  req.mutable_spec()->mutable_shear_test()->mutable_shear()->set_shear_velocity_m_s(0.01);
  grpc::ClientContext ctx;
  v1::Job job;
  const grpc::Status submitted = server_->Jobs()->SubmitJob(&ctx, req, &job);
  ASSERT_TRUE(submitted.ok()) << submitted.error_message();
  EXPECT_EQ(job.kind(), v1::JOB_KIND_SHEAR_TEST);
  // Progress passes through both stages, with the shear figures while shearing.
  bool saw_consolidation = false, saw_shear = false;
  job = WaitFor(job.name(), [&](const v1::Job& j) {
    saw_consolidation |= j.progress().stage() == "consolidation";
    if (j.progress().stage() == "shear" && j.progress().shear_ratio() > 0.0) {
      saw_shear = true;
      EXPECT_GT(j.progress().normal_stress_pa(), 0.0);
      EXPECT_GT(j.progress().fraction(), 0.2);
      EXPECT_LE(j.progress().fraction(), 1.0);
    }
    return IsDone(j);
  }, 120.0);
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << job.error().message() << server_->log();
  EXPECT_TRUE(saw_consolidation);
  EXPECT_TRUE(saw_shear);
  const v1::ResultInfo& r = job.result();
  EXPECT_EQ(r.file_name(), "shear_test.h5");
  EXPECT_EQ(r.bodies(), 60);
  EXPECT_GT(r.void_ratio(), 0.3);
  EXPECT_GT(r.peak_friction_angle_deg(), 5.0);
  EXPECT_LT(r.peak_friction_angle_deg(), 80.0);
  EXPECT_GE(r.peak_friction_angle_deg(), r.residual_friction_angle_deg() - 1e-9);
  // The downloaded file is the direct-shear result the figures came from.
  const CliResult fetched = RunClient("fetch " + job.name() + " -o " + Path("shear.h5") + Server());
  ASSERT_EQ(fetched.exit_code, 0) << fetched.output;
  H5::H5File file(Path("shear.h5"), H5F_ACC_RDONLY);
  EXPECT_EQ(h5::ReadStringAttribute(file, "format"), "graindem.direct_shear");
  EXPECT_DOUBLE_EQ(h5::ReadDoubleAttribute(file, "peak_friction_angle_deg"),
                   r.peak_friction_angle_deg());
  EXPECT_EQ(h5::ReadInt64Attribute(file, "escaped_bodies"), 0);
}

TEST_F(ServiceE2E, ShearTestOfAStoredSpecimenJobAndOfAJobThatIsNotOne) {
  StartServer();
  v1::SubmitJobRequest req;
  *req.mutable_spec()->mutable_specimen() = SmallSpecimen();
  v1::Job specimen;
  {
    grpc::ClientContext ctx;
    const grpc::Status submitted = server_->Jobs()->SubmitJob(&ctx, req, &specimen);
    ASSERT_TRUE(submitted.ok()) << submitted.error_message();
  }
  specimen = WaitFor(specimen.name(), IsDone, 120.0);
  ASSERT_EQ(specimen.state(), v1::SUCCEEDED) << specimen.error().message();
  EXPECT_EQ(specimen.result().file_name(), "specimen.h5");
  EXPECT_GT(specimen.result().void_ratio(), 0.3);

  v1::SubmitJobRequest shear;
  shear.mutable_spec()->mutable_shear_test()->set_specimen_job(specimen.name());
  *shear.mutable_spec()->mutable_shear_test()->mutable_shear() = FastShear();
  v1::Job job;
  {
    grpc::ClientContext ctx;
    const grpc::Status submitted = server_->Jobs()->SubmitJob(&ctx, shear, &job);
    ASSERT_TRUE(submitted.ok()) << submitted.error_message();
  }
  job = WaitFor(job.name(), IsDone, 120.0);
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << job.error().message();
  EXPECT_EQ(job.result().bodies(), 60);
  // Sheared at the specimen's own consolidation stress (normal_stress_pa = 0).
  const CliResult fetched = RunClient("fetch " + job.name() + " -o " + Path("shear.h5") + Server());
  ASSERT_EQ(fetched.exit_code, 0) << fetched.output;
  H5::H5File file(Path("shear.h5"), H5F_ACC_RDONLY);
  EXPECT_DOUBLE_EQ(h5::ReadDoubleAttribute(file, "normal_stress_target_pa"), 20e3);
  EXPECT_DOUBLE_EQ(h5::ReadDoubleAttribute(file, "initial_void_ratio"),
                   specimen.result().void_ratio());

  // A scene job is not a specimen: FAILED_PRECONDITION naming the field.
  const std::string scene = Submit(WriteScene("scene.json", 8, 0.002));
  WaitFor(scene, IsDone);
  shear.mutable_spec()->mutable_shear_test()->set_specimen_job(scene);
  grpc::ClientContext ctx;
  const grpc::Status s = server_->Jobs()->SubmitJob(&ctx, shear, &job);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("spec.shear_test.specimen_job"), std::string::npos)
      << s.error_message();
}

TEST_F(ServiceE2E, CampaignJobFitsMohrCoulombOverItsTests) {
  StartServer({"--progress-interval", "0.001"});
  v1::SubmitJobRequest req;
  v1::CampaignSpec* c = req.mutable_spec()->mutable_campaign();
  *c->mutable_specimen() = SmallSpecimen();
  c->mutable_specimen()->set_particle_count(40);
  c->add_normal_stresses_pa(10e3);
  c->add_normal_stresses_pa(20e3);
  *c->mutable_shear() = FastShear();
  c->mutable_shear()->set_max_shear_ratio(0.05);
  v1::Job job;
  {
    grpc::ClientContext ctx;
    const grpc::Status submitted = server_->Jobs()->SubmitJob(&ctx, req, &job);
    ASSERT_TRUE(submitted.ok()) << submitted.error_message();
  }
  int max_test = 0;
  job = WaitFor(job.name(), [&](const v1::Job& j) {
    max_test = std::max(max_test, j.progress().test_index());
    if (j.state() == v1::RUNNING && j.progress().test_index() > 0) {
      EXPECT_EQ(j.progress().test_count(), 2);
    }
    return IsDone(j);
  }, 180.0);
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << job.error().message();
  EXPECT_EQ(max_test, 2) << "progress names the test being run";
  EXPECT_EQ(job.result().file_name(), "campaign.h5");
  const CliResult fetched =
      RunClient("fetch " + job.name() + " -o " + Path("campaign.h5") + Server());
  ASSERT_EQ(fetched.exit_code, 0) << fetched.output;
  H5::H5File file(Path("campaign.h5"), H5F_ACC_RDONLY);
  EXPECT_EQ(h5::ReadStringAttribute(file, "format"), "graindem.direct_shear_campaign");
}

TEST_F(ServiceE2E, SubmitShearTestFromFlagsWatchesAndPrintsTheFrictionAngles) {
  StartServer();
  const CliResult r = RunClient(
      "submit --shear-test --particles 60 --box-m 0.006,0.006,0.018 --target-stress 20e3 "
      "--rayleigh-fraction 0.2 --shear-velocity 0.05 --max-shear-ratio 0.08 --seed 5 --watch" +
      Server());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("SUCCEEDED"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("peak friction angle"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("shear_test.h5"), std::string::npos) << r.output;
  const CliResult both = RunClient("submit --shear-test --campaign" + Server());
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.output.find("choose one of"), std::string::npos) << both.output;
  const CliResult bad = RunClient("submit --shear-test --rayleigh-fraction 0.3" + Server());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("spec.shear_test.shear.rayleigh_fraction"), std::string::npos)
      << bad.output;
}

TEST_F(ServiceE2E, TemplatesListHoldsTheBuiltInLibraryAndThePlainSphere) {
  StartServer();
  grpc::ClientContext ctx;
  v1::ListTemplatesRequest req;
  v1::ListTemplatesResponse resp;
  ASSERT_TRUE(server_->Templates()->ListTemplates(&ctx, req, &resp).ok());
  // The ten bundled NIST particles (data/nist-sand-sh) and the plain sphere, in name order.
  ASSERT_EQ(resp.templates_size(), 11);
  EXPECT_EQ(resp.total_size(), 11);
  EXPECT_EQ(resp.templates(0).name(), "templates/ma106a-1-fine-anm-00003");
  EXPECT_EQ(resp.templates(0).library(), "builtin:nist-sand.h5");
  EXPECT_EQ(resp.templates(0).kind(), v1::TEMPLATE_KIND_CLUMP);
  EXPECT_GT(resp.templates(0).sphere_count(), 10);
  EXPECT_EQ(resp.templates(10).name(), "templates/sphere");
  for (const v1::ShapeTemplate& t : resp.templates()) {
    EXPECT_EQ(t.spheres_size(), 0);  // BASIC view by default
  }
  grpc::ClientContext ctx2;
  v1::GetTemplateRequest get;
  get.set_name("templates/sphere");
  v1::ShapeTemplate t;
  ASSERT_TRUE(server_->Templates()->GetTemplate(&ctx2, get, &t).ok());
  EXPECT_EQ(t.spheres_size(), 1);
  EXPECT_DOUBLE_EQ(t.spheres(0).radius_m(), 0.5e-3);
}

}  // namespace
}  // namespace graindem::testing
