// The operations endpoint of a real graindemd process (--metrics-listen): the Prometheus text
// against the job table read over gRPC, the JSON job feed, the dashboard page in headless
// Chromium, the health probe (liveness and readiness) and the --config file.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "tests/e2e/server_process.h"
#include "tests/server/sphere_drop_scene.h"
#include "tests/support/job_polling.h"
#include "tests/support/test_dir.h"

namespace graindem::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kProbe = std::string(GRAINDEM_BINARY_DIR) + "/graindem-health";

bool IsTerminal(v1::JobState s) {
  return s == v1::SUCCEEDED || s == v1::FAILED || s == v1::CANCELLED;
}

// "name{labels}" → value, for every sample line of a Prometheus text exposition.
std::map<std::string, double> ParseSamples(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t space = line.rfind(' ');
    out[line.substr(0, space)] = std::stod(line.substr(space + 1));
  }
  return out;
}

class OpsE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshTestDir("graindem_ops_");
  }
  void TearDown() override {
    server_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  void StartServer(std::vector<std::string> args) {
    args.insert(args.end(), {"--metrics-listen", "127.0.0.1:0", "--metrics-port-file",
                             Path("metrics-port"), "--progress-interval", "0.02"});
    server_ = std::make_unique<ServerProcess>(Path("data"), std::move(args));
    ASSERT_TRUE(server_->Start()) << server_->log();
    std::ifstream in(Path("metrics-port"));
    ASSERT_TRUE(in >> metrics_port_) << server_->log();
    http_ = std::make_unique<httplib::Client>("127.0.0.1", metrics_port_);
  }

  std::string HttpGet(const std::string& path, std::string* content_type = nullptr) {
    auto res = http_->Get(path.c_str());
    EXPECT_TRUE(res) << path;
    if (!res) return "";
    EXPECT_EQ(res->status, 200) << path;
    if (content_type != nullptr) *content_type = res->get_header_value("Content-Type");
    return res->body;
  }
  std::map<std::string, double> Metrics() { return ParseSamples(HttpGet("/metrics")); }

  // A scene job of `spheres` spheres over `duration_s` simulated seconds.
  grpc::Status Submit(int spheres, double duration_s, v1::Job* job) {
    SphereDropOptions o;
    o.spheres = spheres;
    o.duration_s = duration_s;
    v1::SubmitJobRequest req;
    req.mutable_spec()->set_scene_json(SphereDropSceneJson(o));
    grpc::ClientContext ctx;
    return server_->Jobs()->SubmitJob(&ctx, req, job);
  }
  v1::Job Get(const std::string& name) { return GetJob(*server_->Jobs(), name); }
  // Polls until `done(job)` (every 10 ms, at most `seconds`).
  template <class Pred>
  v1::Job WaitFor(const std::string& name, Pred done, double seconds = 20.0) {
    return WaitForJob(*server_->Jobs(), name, done, seconds);
  }
  void Cancel(const std::string& name) {
    grpc::ClientContext ctx;
    v1::CancelJobRequest req;
    req.set_name(name);
    v1::Job job;
    ASSERT_TRUE(server_->Jobs()->CancelJob(&ctx, req, &job).ok());
  }
  v1::Job StartRunningJob(int spheres) {
    v1::Job job;
    EXPECT_TRUE(Submit(spheres, 50.0, &job).ok());
    return WaitFor(job.name(), [](const v1::Job& j) {
      return j.state() == v1::RUNNING && j.progress().steps_per_second() > 0.0 &&
             j.progress().step() > 0;
    });
  }

  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
  int metrics_port_ = 0;
  std::unique_ptr<httplib::Client> http_;
};

TEST_F(OpsE2E, MetricsMatchTheJobTable) {
  StartServer({"--workers", "1"});
  std::string type;
  HttpGet("/metrics", &type);
  EXPECT_EQ(type, "text/plain; version=0.0.4; charset=utf-8");

  const v1::Job a = StartRunningJob(27);
  ASSERT_EQ(a.state(), v1::RUNNING) << server_->log();
  v1::Job b;
  ASSERT_TRUE(Submit(8, 50.0, &b).ok());  // waits: one worker
  v1::Job refused;
  EXPECT_EQ(Submit(0, -1.0, &refused).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Submit(0, -1.0, &refused).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  {
    grpc::ClientContext ctx;
    v1::GetJobRequest req;
    req.set_name("jobs/no-such-job");
    v1::Job j;
    EXPECT_EQ(server_->Jobs()->GetJob(&ctx, req, &j).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  // One open WatchJob stream on the running job.
  grpc::ClientContext watch_ctx;
  v1::WatchJobRequest wreq;
  wreq.set_name(a.name());
  auto reader = server_->Jobs()->WatchJob(&watch_ctx, wreq);
  v1::JobUpdate first;
  ASSERT_TRUE(reader->Read(&first));

  auto m = Metrics();
  EXPECT_EQ(m["graindem_ready"], 1.0);
  EXPECT_EQ(m["graindem_workers"], 1.0);
  EXPECT_EQ(m["graindem_jobs{state=\"running\"}"], 1.0);
  EXPECT_EQ(m["graindem_jobs{state=\"queued\"}"], 1.0);
  EXPECT_EQ(m["graindem_jobs{state=\"succeeded\"}"], 0.0);
  EXPECT_EQ(m["graindem_queue_length"], 1.0);
  EXPECT_EQ(m["graindem_watch_subscribers"], 1.0);
  EXPECT_EQ(
      m["graindem_rejected_requests_total{method=\"/graindem.v1.Jobs/SubmitJob\",code=\"INVALID_ARGUMENT\"}"],
      2.0);
  EXPECT_EQ(m["graindem_rejected_requests_total{method=\"/graindem.v1.Jobs/GetJob\",code=\"NOT_FOUND\"}"],
            1.0);
  // Sphere-steps: the running job's 27 spheres times its own steps per second, which the
  // server measured (and GetJob reports) in the same range.
  const std::string job_label = "{job=\"" + a.name() + "\"}";
  const double sps = m["graindem_job_steps_per_second" + job_label];
  EXPECT_GT(sps, 0.0);
  EXPECT_NEAR(m["graindem_engine_sphere_steps_per_second"], 27.0 * sps, 1e-9 * 27.0 * sps);
  const double fraction = m["graindem_job_progress_ratio" + job_label];
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(fraction, 1.0);
  // Nothing finished yet: an empty histogram.
  EXPECT_EQ(m["graindem_job_duration_seconds_count"], 0.0);

  Cancel(b.name());  // cancelled while queued: never ran, not in the duration histogram
  Cancel(a.name());
  const v1::Job done = WaitFor(a.name(), [](const v1::Job& j) { return IsTerminal(j.state()); });
  ASSERT_EQ(done.state(), v1::CANCELLED);
  v1::JobUpdate u;
  while (reader->Read(&u)) {
  }
  EXPECT_TRUE(reader->Finish().ok());

  const auto deadline = Clock::now() + std::chrono::seconds(5);
  m = Metrics();
  while (m["graindem_watch_subscribers"] != 0.0 && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    m = Metrics();
  }
  EXPECT_EQ(m["graindem_watch_subscribers"], 0.0);
  EXPECT_EQ(m["graindem_jobs{state=\"cancelled\"}"], 2.0);
  EXPECT_EQ(m["graindem_jobs{state=\"running\"}"], 0.0);
  EXPECT_EQ(m["graindem_queue_length"], 0.0);
  EXPECT_EQ(m["graindem_engine_sphere_steps_per_second"], 0.0);
  EXPECT_EQ(m.count("graindem_job_steps_per_second" + job_label), 0u);
  const double d =
      static_cast<double>(done.end_time_unix_ms() - done.start_time_unix_ms()) / 1000.0;
  EXPECT_EQ(m["graindem_job_duration_seconds_count"], 1.0);
  EXPECT_NEAR(m["graindem_job_duration_seconds_sum"], d, 1e-9);
  for (const char* le : {"1", "10", "60", "300", "1800", "3600", "14400", "86400"}) {
    const double expected = d <= std::stod(le) ? 1.0 : 0.0;
    EXPECT_EQ(m["graindem_job_duration_seconds_bucket{le=\"" + std::string(le) + "\"}"], expected)
        << "le " << le << " s, duration " << d << " s";
  }
  EXPECT_EQ(m["graindem_job_duration_seconds_bucket{le=\"+Inf\"}"], 1.0);
}

TEST_F(OpsE2E, JobFeedIsTheJobListWithoutSpecs) {
  StartServer({"--workers", "1"});
  v1::Job small;
  ASSERT_TRUE(Submit(8, 0.002, &small).ok());
  WaitFor(small.name(), [](const v1::Job& j) { return IsTerminal(j.state()); });
  const v1::Job running = StartRunningJob(8);
  std::string type;
  const std::string json = HttpGet("/v1/jobs", &type);
  EXPECT_EQ(type, "application/json");
  v1::ListJobsResponse feed;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &feed).ok()) << json;
  grpc::ClientContext ctx;
  v1::ListJobsRequest req;
  v1::ListJobsResponse list;
  ASSERT_TRUE(server_->Jobs()->ListJobs(&ctx, req, &list).ok());
  ASSERT_EQ(feed.jobs_size(), 2);
  EXPECT_EQ(feed.total_size(), 2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(feed.jobs(k).name(), list.jobs(k).name());
    EXPECT_FALSE(feed.jobs(k).has_spec());
  }
  EXPECT_EQ(feed.jobs(0).name(), running.name());  // newest first
  EXPECT_EQ(feed.jobs(0).state(), v1::RUNNING);
  EXPECT_EQ(feed.jobs(1).state(), v1::SUCCEEDED);
  EXPECT_EQ(feed.jobs(1).progress().fraction(), 1.0);
  EXPECT_EQ(feed.jobs(1).result().sha256_hex(), Get(small.name()).result().sha256_hex());
  // Zero values are printed, so dashboards always find every field.
  EXPECT_NE(json.find("\"checkpointStep\""), std::string::npos);
  Cancel(running.name());
}

// The dashboard in headless Chromium: after a few polls (every 200 ms) the table shows the
// running job with a progress bar, and the fraction it shows has grown since the page first
// saw the job and lies between the job's fractions read before and after the page ran.
TEST_F(OpsE2E, DashboardShowsARunningJobAndUpdates) {
  if (RunCommand("command -v chromium").exit_code != 0) GTEST_SKIP() << "chromium not installed";
  StartServer({"--workers", "1"});
  const v1::Job before = StartRunningJob(27);
  ASSERT_EQ(before.state(), v1::RUNNING);
  const CommandResult page = RunCommand(
      "chromium --headless --no-sandbox --disable-gpu --virtual-time-budget=3000 "
      "--user-data-dir=" + Path("chromium-profile") + " --dump-dom 'http://127.0.0.1:" +
      std::to_string(metrics_port_) + "/?interval_ms=200' 2>/dev/null");
  const v1::Job after = Get(before.name());
  ASSERT_EQ(page.exit_code, 0) << page.output;
  std::smatch polls;
  ASSERT_TRUE(std::regex_search(page.output, polls, std::regex("data-polls=\"([0-9]+)\"")))
      << page.output;
  EXPECT_GE(std::stoi(polls[1]), 3) << page.output;
  std::smatch row;
  const std::regex row_re("<tr class=\"RUNNING\" data-job=\"" + before.name() +
                          "\" data-state=\"RUNNING\" data-fraction=\"([0-9.e-]+)\" "
                          "data-first-fraction=\"([0-9.e-]+)\">(.*?)</tr>");
  ASSERT_TRUE(std::regex_search(page.output, row, row_re)) << page.output;
  const double shown = std::stod(row[1]);
  const double first = std::stod(row[2]);
  EXPECT_GT(shown, first) << "the page did not update the job's progress";
  EXPECT_GE(first, before.progress().fraction());
  EXPECT_LE(shown, after.progress().fraction());
  EXPECT_NE(row[3].str().find("role=\"progressbar\""), std::string::npos) << row[3];
  EXPECT_NE(row[3].str().find("class=\"fill\" style=\"width:"), std::string::npos) << row[3];
  Cancel(before.name());
}

TEST_F(OpsE2E, HealthProbeReportsLivenessAndReadiness) {
  StartServer({});
  const std::string at = " --address " + server_->address();
  EXPECT_EQ(RunCommand(kProbe + at).exit_code, 0);  // graindem.v1.Jobs: accepting jobs
  EXPECT_EQ(RunCommand(kProbe + at + " --service ''").exit_code, 0);
  const CommandResult unknown = RunCommand(kProbe + at + " --service graindem.v1.Nothing");
  EXPECT_EQ(unknown.exit_code, 1) << unknown.output;
  EXPECT_NE(unknown.output.find("unknown"), std::string::npos) << unknown.output;
  EXPECT_EQ(Metrics()["graindem_ready"], 1.0);
  EXPECT_EQ(server_->Terminate(), 0);
  const CommandResult gone = RunCommand(kProbe + at + " --timeout 1");
  EXPECT_EQ(gone.exit_code, 1) << gone.output;
}

TEST_F(OpsE2E, ConfigFileSetsFlagsAndCommandLineWins) {
  std::ofstream(Path("graindemd.conf")) << "# test\nworkers = 3\nengine-threads = 2\n"
                                        << "queue-limit = 5\n";
  StartServer({"--config", Path("graindemd.conf"), "--engine-threads", "1"});
  auto m = Metrics();
  EXPECT_EQ(m["graindem_workers"], 3.0);
  EXPECT_EQ(m["graindem_engine_threads"], 1.0);
  server_.reset();

  // The shipped configuration file is accepted as it is (paths overridden on the command line).
  const std::string shipped = std::string(GRAINDEM_SOURCE_DIR) + "/deploy/graindemd.conf";
  ServerProcess with_shipped(Path("data2"), {"--config", shipped, "--metrics-listen", "127.0.0.1:0"});
  ASSERT_TRUE(with_shipped.Start()) << with_shipped.log();
  EXPECT_EQ(with_shipped.Terminate(), 0) << with_shipped.log();

  // An unknown key is refused, by name, and nothing starts.
  std::ofstream(Path("bad.conf")) << "workers = 2\nwrokers = 3\n";
  const CommandResult bad =
      RunCommand("timeout 10 " + std::string(GRAINDEM_BINARY_DIR) + "/graindemd --config " +
                 Path("bad.conf") + " --listen 127.0.0.1:0 --data-dir " + Path("data3"));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.exit_code, 124) << "graindemd started with an unknown config key";
  EXPECT_NE(bad.output.find("wrokers"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(Path("data3"))) << "nothing is written for a bad configuration";

  // A malformed --metrics-listen is refused before anything starts, naming the option.
  const CommandResult bad_listen =
      RunCommand("timeout 10 " + std::string(GRAINDEM_BINARY_DIR) +
                 "/graindemd --listen 127.0.0.1:0 --metrics-listen 127.0.0.1:70000 --data-dir " +
                 Path("data4"));
  EXPECT_EQ(bad_listen.exit_code, 2) << bad_listen.output;
  EXPECT_NE(bad_listen.output.find("--metrics-listen: '127.0.0.1:70000'"), std::string::npos)
      << bad_listen.output;
  EXPECT_FALSE(fs::exists(Path("data4")));
}

}  // namespace
}  // namespace graindem::testing
