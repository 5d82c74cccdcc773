// Fault injection against a real graindemd process: a full disk (a small tmpfs in a private
// mount namespace, skipped where mounting is not allowed), a store that cannot be written,
// restarts and kill -9 at random moments. After each the server must tell the truth about
// its readiness and its jobs.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <httplib.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <future>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "tests/e2e/server_process.h"
#include "tests/server/hdf5_compare.h"
#include "tests/server/sphere_drop_scene.h"
#include "tests/support/test_dir.h"

namespace graindem::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kProbe = std::string(GRAINDEM_BINARY_DIR) + "/graindem-health";

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

class FaultsE2E : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = FreshTestDir("graindem_faults_"); }
  void TearDown() override {
    server_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  std::unique_ptr<ServerProcess> MakeServer(std::vector<std::string> args) {
    args.insert(args.end(), {"--metrics-listen", "127.0.0.1:0", "--metrics-port-file",
                             Path("metrics-port"), "--progress-interval", "0.02"});
    return std::make_unique<ServerProcess>(Path("data"), std::move(args));
  }
  void Started() {
    ASSERT_TRUE(server_->Start()) << server_->log();
    std::ifstream in(Path("metrics-port"));
    int port = 0;
    ASSERT_TRUE(in >> port) << server_->log();
    http_ = std::make_unique<httplib::Client>("127.0.0.1", port);
  }
  // The gRPC readiness (graindem.v1.Jobs SERVING) as graindem-health reports it.
  bool GrpcReady() {
    return RunCommand(kProbe + " --timeout 2 --address " + server_->address()).exit_code == 0;
  }
  std::string Body(const std::string& path) {
    auto res = http_->Get(path.c_str());
    EXPECT_TRUE(res) << path << ": no answer (" << httplib::to_string(res.error()) << ")";
    return res ? res->body : "";
  }
  int HttpStatus(const std::string& path) {
    auto res = http_->Get(path.c_str());
    return res ? res->status : -1;
  }
  // Waits ≤ `seconds` until both readiness signals say `ready`; the time it took [s], or −1.
  double WaitReady(bool ready, double seconds) {
    const auto start = Clock::now();
    while (SecondsSince(start) < seconds) {
      if (GrpcReady() == ready && (HttpStatus("/readyz") == 200) == ready) return SecondsSince(start);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1.0;
  }
  grpc::Status Submit(const SphereDropOptions& o, v1::Job* job, const std::string& request_id = "") {
    v1::SubmitJobRequest req;
    req.mutable_spec()->set_scene_json(SphereDropSceneJson(o));
    req.set_request_id(request_id);
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    return server_->Jobs()->SubmitJob(&ctx, req, job);
  }
  v1::Job Get(const std::string& name) {
    grpc::ClientContext ctx;
    v1::GetJobRequest req;
    req.set_name(name);
    v1::Job job;
    EXPECT_TRUE(server_->Jobs()->GetJob(&ctx, req, &job).ok());
    return job;
  }
  v1::Job WaitTerminal(const std::string& name, double seconds) {
    const auto start = Clock::now();
    v1::Job job = Get(name);
    while (SecondsSince(start) < seconds && (job.state() == v1::QUEUED || job.state() == v1::RUNNING)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      job = Get(name);
    }
    return job;
  }
  // Every file under `root` whose name ends with `suffix`.
  static std::vector<std::string> FilesEndingWith(const fs::path& root, const std::string& suffix) {
    std::vector<std::string> out;
    std::error_code ec;
    for (fs::recursive_directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string p = it->path().string();
      if (p.size() >= suffix.size() && p.compare(p.size() - suffix.size(), suffix.size(), suffix) == 0) {
        out.push_back(p);
      }
    }
    return out;
  }

  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<httplib::Client> http_;
};

// Fills the file system of `path` until a write fails (ENOSPC); the bytes written.
std::int64_t FillDisk(const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const std::string block(64 << 10, 'x');
  std::int64_t written = 0;
  while (out.write(block.data(), static_cast<std::streamsize>(block.size()))) {
    out.flush();
    if (!out) break;
    written += static_cast<std::int64_t>(block.size());
  }
  return written;
}

TEST_F(FaultsE2E, OnAFullDiskTheServerIsNotReadyRefusesWithResourceExhaustedAndLeavesNothingHalfWritten) {
  // A 16 MiB tmpfs in a private mount namespace (user namespace where not root) holds the job
  // store; graindemd runs inside it, and the test reaches it through /proc/<pid>/root.
  const std::string store = Path("store");
  fs::create_directories(store);
  const CommandResult can = RunCommand("unshare -rm sh -c 'mount -t tmpfs -o size=1m tmpfs " +
                                       store + "' 2>&1");
  if (can.exit_code != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs in a private mount namespace here (" << can.output
                 << "); the full-disk test needs `unshare -rm` and tmpfs mounts";
  }
  server_ = MakeServer({"--store-probe-interval", "0.1"});
  server_->SetCommandPrefix({"unshare", "-rm", "sh", "-c",
                             "mount -t tmpfs -o size=16m tmpfs " + store + " && exec \"$0\" \"$@\""});
  server_->SetStoreDir(store);
  Started();
  const std::string inside = "/proc/" + std::to_string(server_->pid()) + "/root" + store;
  ASSERT_TRUE(fs::exists(inside + "/jobs")) << server_->log();
  ASSERT_GE(WaitReady(true, 5.0), 0.0) << server_->log();

  // A job whose result (about 3 MB of trajectory) is larger than what is left on the disk.
  SphereDropOptions big;
  big.spheres = 200;
  big.duration_s = 0.1;
  big.trajectory_interval_s = 0.0005;
  // The disk full: NOT_SERVING on gRPC and 503 on /readyz within a few probe intervals.
  const std::string filler = inside + "/filler";
  ASSERT_GT(FillDisk(filler), 8 << 20);
  const double not_ready_after = WaitReady(false, 5.0);
  ASSERT_GE(not_ready_after, 0.0) << server_->log();
  std::printf("full disk -> NOT_SERVING after %.3f s (probe interval 0.1 s)\n", not_ready_after);
  std::string metrics = Body("/metrics");
  EXPECT_NE(metrics.find("graindem_store_writable 0"), std::string::npos);
  EXPECT_NE(metrics.find("graindem_ready 0"), std::string::npos);
  v1::Job job;
  grpc::Status refused = Submit(big, &job);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
  EXPECT_TRUE(fs::is_empty(inside + "/jobs")) << "a refused job left a folder";

  // 512 KiB free: the records fit, the result does not. The job FAILS with RESOURCE_EXHAUSTED
  // and leaves neither a result nor a temporary file.
  fs::resize_file(filler, fs::file_size(filler) - (512 << 10));
  ASSERT_GE(WaitReady(true, 5.0), 0.0) << server_->log();
  ASSERT_TRUE(Submit(big, &job).ok()) << server_->log();
  job = WaitTerminal(job.name(), 60.0);
  EXPECT_EQ(job.state(), v1::FAILED) << server_->log();
  EXPECT_EQ(job.error().code(), static_cast<int>(grpc::StatusCode::RESOURCE_EXHAUSTED))
      << job.error().message() << " free " << fs::space(inside).available << " log " << server_->log();
  EXPECT_TRUE(FilesEndingWith(inside, ".tmp").empty()) << server_->log();
  EXPECT_FALSE(fs::exists(inside + "/jobs/" + job.name().substr(5) + "/result.h5"));

  // Space again: ready again, and an ordinary job succeeds.
  fs::remove(filler);
  const double ready_after = WaitReady(true, 5.0);
  ASSERT_GE(ready_after, 0.0) << server_->log();
  std::printf("space freed -> SERVING after %.3f s\n", ready_after);
  SphereDropOptions small;
  small.spheres = 8;
  small.duration_s = 0.005;
  ASSERT_TRUE(Submit(small, &job).ok()) << server_->log();
  EXPECT_EQ(WaitTerminal(job.name(), 20.0).state(), v1::SUCCEEDED) << server_->log();
  EXPECT_EQ(Get(job.name()).state(), v1::SUCCEEDED);
}

TEST_F(FaultsE2E, FailedAndCancelledJobsStayTheirStateAcrossRestartsAndQuarantinesAreCounted) {
  server_ = MakeServer({});
  Started();
  // FAILED: a speed limit every falling sphere passes (the run stops as a numerical blow-up).
  v1::Scene scene;
  SphereDropOptions o;
  o.spheres = 8;
  o.duration_s = 0.005;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(SphereDropSceneJson(o), &scene).ok());
  scene.set_max_speed_m_s(1e-6);  // every sphere falls faster than this: the job FAILS
  v1::SubmitJobRequest req;
  *req.mutable_spec()->mutable_scene() = scene;
  v1::Job failed;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(server_->Jobs()->SubmitJob(&ctx, req, &failed).ok());
  }
  failed = WaitTerminal(failed.name(), 20.0);
  ASSERT_EQ(failed.state(), v1::FAILED) << server_->log();
  v1::Job cancelled;
  o.duration_s = 50.0;
  ASSERT_TRUE(Submit(o, &cancelled).ok());
  {
    grpc::ClientContext ctx;
    v1::CancelJobRequest cancel;
    cancel.set_name(cancelled.name());
    v1::Job out;
    ASSERT_TRUE(server_->Jobs()->CancelJob(&ctx, cancel, &out).ok());
  }
  ASSERT_EQ(WaitTerminal(cancelled.name(), 20.0).state(), v1::CANCELLED);
  // A damaged record beside them.
  server_->Kill();
  fs::create_directories(dir_ / "data" / "jobs" / "broken");
  std::ofstream(dir_ / "data" / "jobs" / "broken" / "job.pb") << "garbage";
  for (int restart = 0; restart < 2; ++restart) {
    server_ = MakeServer({});
    Started();
    const v1::Job f = Get(failed.name());
    EXPECT_EQ(f.state(), v1::FAILED) << "restart " << restart;
    EXPECT_EQ(f.error().message(), failed.error().message());
    EXPECT_EQ(f.attempts(), 1);
    EXPECT_EQ(Get(cancelled.name()).state(), v1::CANCELLED);
    const std::string metrics = Body("/metrics");
    // The broken record was set aside at the first restart only.
    EXPECT_NE(metrics.find(std::string("graindem_quarantined_total{what=\"record\"} ") +
                           (restart == 0 ? "1" : "0")),
              std::string::npos)
        << metrics;
    server_->Kill();
  }
  EXPECT_NE(server_->log().find("error"), std::string::npos);
}


// --- Secure by default ---------------------------------------------------------------------

const std::string kServerBinary = std::string(GRAINDEM_BINARY_DIR) + "/graindemd";

TEST_F(FaultsE2E, ANonLoopbackListenWithoutTlsAndTokenIsRefusedUnlessAllowedAndTheHttpHostIsChecked) {
  const std::string data = " --data-dir " + Path("data");
  std::ofstream(Path("token")) << "t0ken-for-the-test\n";
  for (const std::string& args : {std::string(" --listen 0.0.0.0:0"),
                                  " --listen 0.0.0.0:0 --token-file " + Path("token"),
                                  std::string(" --metrics-listen 0.0.0.0:0")}) {
    const CommandResult r = RunCommand("timeout 20 " + kServerBinary + data + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find("not a loopback address"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--allow-insecure"), std::string::npos) << r.output;
  }
  // Explicitly allowed: it serves, and says so.
  server_ = MakeServer({"--allow-insecure", "--allowed-host", "graindemd.example"});
  server_->SetListen("0.0.0.0:0");
  Started();
  EXPECT_NE(server_->log().find("--allow-insecure: serving 0.0.0.0:0 without"), std::string::npos);
  grpc::ClientContext ctx;
  v1::ListJobsRequest list;
  v1::ListJobsResponse jobs;
  EXPECT_TRUE(server_->Jobs()->ListJobs(&ctx, list, &jobs).ok());
  // Without a token the HTTP endpoint answers only to this machine's names (DNS rebinding).
  EXPECT_EQ(HttpStatus("/metrics"), 200);  // Host: 127.0.0.1
  EXPECT_EQ(http_->Get("/v1/jobs", {{"Host", "localhost:9464"}})->status, 200);
  EXPECT_EQ(http_->Get("/v1/jobs", {{"Host", "graindemd.example"}})->status, 200);
  EXPECT_EQ(http_->Get("/v1/jobs", {{"Host", "evil.example"}})->status, 403);
  EXPECT_EQ(http_->Get("/", {{"Host", "evil.example:9464"}})->status, 403);
  EXPECT_EQ(http_->Get("/readyz", {{"Host", "evil.example"}})->status, 200);  // probes: any Host
}

// One bidirectional reflection call (list_services); the answer's bytes and the final status.
grpc::Status ListServices(const std::shared_ptr<grpc::Channel>& channel, const std::string& token,
                          std::string* answer) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext ctx;
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::CompletionQueue cq;
  auto call = stub.PrepareCall(&ctx, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  void* tag = nullptr;
  bool ok = false;
  auto step = [&](std::intptr_t t) {
    EXPECT_TRUE(cq.Next(&tag, &ok));
    EXPECT_EQ(reinterpret_cast<std::intptr_t>(tag), t);
    return ok;
  };
  call->StartCall(reinterpret_cast<void*>(1));
  step(1);
  const std::string request = std::string("\x3a\x01*", 3);  // list_services = "*"
  grpc::Slice slice(request);
  grpc::ByteBuffer send(&slice, 1);
  call->Write(send, reinterpret_cast<void*>(2));
  step(2);
  grpc::ByteBuffer reply;
  call->Read(&reply, reinterpret_cast<void*>(3));
  if (step(3)) {
    std::vector<grpc::Slice> slices;
    (void)reply.Dump(&slices);
    for (const grpc::Slice& sl : slices) answer->append(reinterpret_cast<const char*>(sl.begin()), sl.size());
  }
  call->WritesDone(reinterpret_cast<void*>(4));
  step(4);
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(5));
  step(5);
  return status;
}

TEST_F(FaultsE2E, WithTlsAndATokenEveryEndpointButTheProbesNeedsTheToken) {
  if (RunCommand("openssl version").exit_code != 0) GTEST_SKIP() << "no openssl to make a certificate";
  // The certificate and token as the container and Kubernetes get them.
  const CommandResult made = RunCommand("bash " + std::string(GRAINDEM_SOURCE_DIR) +
                                        "/deploy/k8s/make-secrets.sh --files " + Path("secrets"));
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const std::string cert = Path("secrets/tls/tls.crt"), key = Path("secrets/tls/tls.key");
  std::string token;
  std::ifstream(Path("secrets/token/token")) >> token;
  ASSERT_EQ(token.size(), 64u);
  server_ = MakeServer({"--tls-cert", cert, "--tls-key", key, "--token-file", Path("secrets/token/token"),
                        "--allowed-host", "graindemd.example"});
  server_->SetListen("0.0.0.0:0");  // not loopback: allowed, since it has TLS and a token
  grpc::SslCredentialsOptions ssl;
  std::ifstream pem_in(cert);
  std::stringstream pem;
  pem << pem_in.rdbuf();
  ssl.pem_root_certs = pem.str();
  server_->SetCredentials(grpc::SslCredentials(ssl));
  Started();

  // gRPC: UNAUTHENTICATED without the token, served with it (the real client, over TLS).
  {
    grpc::ClientContext ctx;
    v1::ListJobsRequest list;
    v1::ListJobsResponse jobs;
    EXPECT_EQ(server_->Jobs()->ListJobs(&ctx, list, &jobs).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
  }
  const std::string at = " --server " + server_->address() + " --tls-ca " + cert;
  EXPECT_EQ(RunClient("list" + at).exit_code, 8);
  EXPECT_EQ(RunClient("list" + at + " --token " + token).exit_code, 0);
  // Health stays open (with TLS).
  EXPECT_EQ(RunCommand(kProbe + " --address " + server_->address() + " --tls-ca " + cert).exit_code, 0);
  // As the container's HEALTHCHECK asks (deploy/Dockerfile).
  EXPECT_EQ(RunCommand(kProbe + " --address " + server_->address() + " --service graindem.v1.Jobs"
                       " --tls-ca " + cert + " --tls-server-name graindemd").exit_code, 0);
  // Reflection: nothing about the services without the token.
  auto channel = grpc::CreateChannel(server_->address(), grpc::SslCredentials(ssl));
  std::string answer;
  EXPECT_EQ(ListServices(channel, "", &answer).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(answer.find("graindem.v1.Jobs"), std::string::npos) << answer;
  answer.clear();
  EXPECT_TRUE(ListServices(channel, token, &answer).ok());
  EXPECT_NE(answer.find("graindem.v1.Jobs"), std::string::npos) << answer;

  // HTTP: probes open; everything else needs the token and an allowed Host.
  EXPECT_EQ(HttpStatus("/healthz"), 200);
  EXPECT_EQ(HttpStatus("/readyz"), 200);
  for (const char* path : {"/metrics", "/v1/jobs", "/"}) EXPECT_EQ(HttpStatus(path), 401) << path;
  const httplib::Headers bearer = {{"Authorization", "Bearer " + token}};
  EXPECT_EQ(http_->Get("/metrics", bearer)->status, 200);
  EXPECT_EQ(http_->Get("/v1/jobs", {{"Authorization", "Bearer wrong"}})->status, 401);
  EXPECT_EQ(HttpStatus("/v1/jobs?token=" + token), 200);  // the dashboard in a browser
  // With a token the token decides, whatever the Host (Prometheus scrapes by pod IP).
  EXPECT_EQ(http_->Get("/metrics", {{"Authorization", "Bearer " + token}, {"Host", "10.1.2.3:9464"}})->status, 200);
  EXPECT_EQ(http_->Get("/metrics", {{"Host", "10.1.2.3:9464"}})->status, 401);
  EXPECT_EQ(http_->Get("/readyz", {{"Host", "evil.example"}})->status, 200);  // probes: any Host
}


// --- The client across a restart ------------------------------------------------------------

// A loopback port free now (the restarted server must come back on the same one).
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

TEST_F(FaultsE2E, TheClientWaitsForAServerThatIsRestartingAndWatchFollowsTheJobAcrossIt) {
  const std::string listen = "127.0.0.1:" + std::to_string(FreePort());
  auto restart = [&] {
    server_ = MakeServer({"--checkpoint-interval", "0.2"});
    server_->SetListen(listen);
    Started();
  };
  restart();
  const std::string at = " --server " + listen + " --timeout 20";
  SphereDropOptions o;
  o.spheres = 64;
  o.duration_s = 0.4;
  v1::Job job;
  ASSERT_TRUE(Submit(o, &job).ok());
  // watch, started while the job runs; the server is killed and back 0.3 s later.
  auto watch = std::async(std::launch::async, [&] { return RunClient("watch " + job.name() + at); });
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  ASSERT_EQ(Get(job.name()).state(), v1::RUNNING) << "the job must outlast the kill";
  server_->Kill();
  const auto down = Clock::now();
  auto status = std::async(std::launch::async, [&] { return RunClient("status " + job.name() + at); });
  std::ofstream(Path("scene.json")) << SphereDropSceneJson(SphereDropOptions{8, 0.005});
  auto submit = std::async(std::launch::async, [&] {
    return RunClient("submit " + Path("scene.json") + " --request-id across-restart" + at);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  restart();
  const CliResult st = status.get();
  const double answered_after = SecondsSince(down);
  EXPECT_EQ(st.exit_code, 0) << st.output;
  EXPECT_NE(st.output.find(job.name()), std::string::npos) << st.output;
  std::printf("status asked while the server was down: answered %.2f s after the kill "
              "(server down 0.3 s + start)\n", answered_after);
  const CliResult sub = submit.get();
  EXPECT_EQ(sub.exit_code, 0) << sub.output;
  const CliResult w = watch.get();
  EXPECT_EQ(w.exit_code, 0) << w.output;
  EXPECT_NE(w.output.find("SUCCEEDED"), std::string::npos) << w.output;
  EXPECT_NE(w.output.find("the server went away"), std::string::npos) << w.output;
  EXPECT_EQ(WaitTerminal(job.name(), 30.0).state(), v1::SUCCEEDED) << server_->log();
  // One job for the request id, however often the submit was tried.
  grpc::ClientContext ctx;
  v1::ListJobsRequest list;
  v1::ListJobsResponse all;
  ASSERT_TRUE(server_->Jobs()->ListJobs(&ctx, list, &all).ok());
  int with_id = 0;
  for (const v1::Job& j : all.jobs()) with_id += j.request_id() == "across-restart" ? 1 : 0;
  EXPECT_EQ(with_id, 1);
  // With no server at all it gives up at --timeout with exit 7 (UNAVAILABLE).
  server_->Kill();
  const auto start = Clock::now();
  const CliResult gone = RunClient("status " + job.name() + " --server " + listen + " --timeout 1");
  EXPECT_EQ(gone.exit_code, 7) << gone.output;
  EXPECT_LT(SecondsSince(start), 5.0);
}


// --- kill -9 at random moments --------------------------------------------------------------

TEST_F(FaultsE2E, RandomKillsOfEveryJobKindLoseNothingDuplicateNothingAndChangeNoResult) {
  const std::string box =
      R"("particle_count": 12, "box_size_m": {"x": 0.006, "y": 0.006, "z": 0.01}, "wall_speed_m_s": 0.5)";
  SphereDropOptions drop;
  drop.spheres = 64;
  drop.duration_s = 0.1;
  v1::JobSpec scene;
  scene.set_scene_json(SphereDropSceneJson(drop));
  std::vector<std::pair<std::string, v1::JobSpec>> kinds = {{"scene", scene}};
  for (const auto& [kind, json] : std::vector<std::pair<std::string, std::string>>{
           {"specimen", "{\"specimen\": {" + box + "}}"},
           {"shear", "{\"shear_test\": {\"specimen\": {" + box + "}, \"shear\": {\"max_shear_ratio\": 0.01}}}"},
           {"campaign", "{\"campaign\": {\"specimen\": {" + box +
                            "}, \"normal_stresses_pa\": [25000, 50000], \"shear\": {\"max_shear_ratio\": 0.01}}}"},
           {"template", R"({"template_build": {"template_id": "killsand", "virtual_sand": {"count": 2}}})"}}) {
    v1::JobSpec spec;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &spec).ok()) << json;
    kinds.emplace_back(kind, spec);
  }
  // The same job ids on both servers: a template records the job that made it.
  auto submit = [&](const std::string& request_id, const v1::JobSpec& spec, v1::Job* job) {
    v1::SubmitJobRequest req;
    *req.mutable_spec() = spec;
    req.set_request_id(request_id);
    req.set_job_id("jobs/k" + request_id.substr(request_id.find('-')));
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    return server_->Jobs()->SubmitJob(&ctx, req, job);
  };
  const std::vector<std::string> args = {"--max-attempts", "1000", "--checkpoint-interval", "0.2"};

  // The reference: every kind once, uninterrupted.
  std::map<std::string, std::string> reference;  // kind → result file
  std::map<std::string, std::string> reference_jobs;  // kind → job name
  server_ = std::make_unique<ServerProcess>(Path("reference"), args);
  ASSERT_TRUE(server_->Start()) << server_->log();
  for (const auto& [kind, spec] : kinds) {
    v1::Job job;
    ASSERT_TRUE(submit("ref-" + kind, spec, &job).ok());
    reference[kind] = Path("reference") + "/jobs/" + job.name().substr(5) + "/result.h5";
    reference_jobs[kind] = job.name();
  }
  for (const auto& [kind, name] : reference_jobs) {
    ASSERT_EQ(WaitTerminal(name, 60.0).state(), v1::SUCCEEDED) << kind << "\n" << server_->log();
  }
  server_->Kill();

  // The same jobs on another server, killed with SIGKILL at random moments; one more small
  // scene job is submitted before each kill (acknowledged ⇒ must survive).
  std::mt19937_64 rng(18);
  std::uniform_int_distribution<int> pause_ms(150, 700);
  auto start_b = [&] {
    server_ = std::make_unique<ServerProcess>(Path("data"), args);
    ASSERT_TRUE(server_->Start()) << server_->log();
  };
  start_b();
  std::map<std::string, std::string> names;  // request id → job name
  for (const auto& [kind, spec] : kinds) {
    v1::Job job;
    ASSERT_TRUE(submit("job-" + kind, spec, &job).ok());
    names["job-" + kind] = job.name();
  }
  SphereDropOptions small;
  small.spheres = 8;
  small.duration_s = 0.005;
  v1::JobSpec extra;
  extra.set_scene_json(SphereDropSceneJson(small));
  const auto kill_phase = Clock::now();
  int kills = 0, killed_running = 0;
  for (; kills < 12; ++kills) {
    v1::Job job;
    const std::string id = "extra-" + std::to_string(kills);
    ASSERT_TRUE(submit(id, extra, &job).ok()) << server_->log();
    names[id] = job.name();
    std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms(rng)));
    grpc::ClientContext ctx;
    v1::ListJobsRequest list;
    list.add_states(v1::RUNNING);
    v1::ListJobsResponse running;
    if (server_->Jobs()->ListJobs(&ctx, list, &running).ok() && running.jobs_size() > 0) ++killed_running;
    server_->Kill();
    start_b();
  }
  const double kill_s = SecondsSince(kill_phase);
  // Every acknowledged job finishes once, SUCCEEDED; resubmitting its request id finds it.
  for (const auto& [id, name] : names) {
    EXPECT_EQ(WaitTerminal(name, 90.0).state(), v1::SUCCEEDED) << id << "\n" << server_->log();
  }
  grpc::ClientContext ctx;
  v1::ListJobsRequest list;
  list.set_page_size(1000);
  v1::ListJobsResponse all;
  ASSERT_TRUE(server_->Jobs()->ListJobs(&ctx, list, &all).ok());
  EXPECT_EQ(all.jobs_size(), static_cast<int>(names.size())) << "lost or duplicated jobs";
  int attempts = 0;
  for (const v1::Job& j : all.jobs()) attempts += j.attempts();
  for (const auto& [id, name] : names) {
    v1::Job again;
    const v1::JobSpec& spec = id.rfind("extra-", 0) == 0 ? extra
                              : [&]() -> const v1::JobSpec& {
                                  for (const auto& [kind, sp] : kinds) {
                                    if ("job-" + kind == id) return sp;
                                  }
                                  return extra;
                                }();
    const grpc::Status st = submit(id, spec, &again);
    ASSERT_TRUE(st.ok()) << id << ": " << st.error_message();
    EXPECT_EQ(again.name(), name) << id;
  }
  // Identical results: every dataset and attribute but the machine's (wall time, rebuilds).
  for (const auto& [kind, file] : reference) {
    const std::string mine = Path("data") + "/jobs/" + names["job-" + kind].substr(5) + "/result.h5";
    EXPECT_EQ(CompareResultFiles(file, mine), "") << kind;
  }
  std::printf("kill -9: %d kills in %.1f s (%d with a job running), %zu jobs of 5 kinds, %d runs "
              "in all: none lost, none duplicated, results equal to the uninterrupted run\n",
              kills, kill_s, killed_running, names.size(), attempts);
  EXPECT_GE(killed_running, 8);
}


// --- Stage checkpoints of laboratory and template jobs --------------------------------------

TEST_F(FaultsE2E, AShearTestAndATemplateJobResumeAfterTheirLastStageWithTheSameResults) {
  const std::string box =
      R"("particle_count": 12, "box_size_m": {"x": 0.006, "y": 0.006, "z": 0.01}, "wall_speed_m_s": 0.5)";
  std::vector<std::pair<std::string, v1::JobSpec>> jobs;
  for (const auto& [id, json] : std::vector<std::pair<std::string, std::string>>{
           {"jobs/stage-shear", "{\"shear_test\": {\"specimen\": {" + box + "}, \"shear\": {\"max_shear_ratio\": 0.02}}}"},
           {"jobs/stage-sand", R"({"template_build": {"template_id": "stagesand", "virtual_sand": {"count": 3}}})"}}) {
    v1::JobSpec spec;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &spec).ok()) << json;
    jobs.emplace_back(id, spec);
  }
  auto submit = [&](const std::string& id, const v1::JobSpec& spec) {
    v1::SubmitJobRequest req;
    *req.mutable_spec() = spec;
    req.set_job_id(id);
    grpc::ClientContext ctx;
    v1::Job job;
    return server_->Jobs()->SubmitJob(&ctx, req, &job);
  };
  // Uninterrupted, on one server; drained in the middle of the last stage, on another.
  server_ = std::make_unique<ServerProcess>(Path("reference"), std::vector<std::string>{});
  ASSERT_TRUE(server_->Start()) << server_->log();
  for (const auto& [id, spec] : jobs) {
    ASSERT_TRUE(submit(id, spec).ok());
    ASSERT_EQ(WaitTerminal(id, 60.0).state(), v1::SUCCEEDED) << server_->log();
  }
  server_->Kill();
  const std::vector<std::string> args = {"--progress-interval", "0.01"};
  for (const auto& [id, spec] : jobs) {
    server_ = std::make_unique<ServerProcess>(Path("data"), args);
    ASSERT_TRUE(server_->Start()) << server_->log();
    ASSERT_TRUE(submit(id, spec).ok());
    const bool shear = spec.has_shear_test();
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    v1::Job job;
    do {
      job = Get(id);
      if (shear ? job.progress().stage() == "shear" : job.progress().step() >= 1) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    } while (Clock::now() < deadline && job.state() != v1::SUCCEEDED);
    ASSERT_EQ(job.state(), v1::RUNNING) << "the last stage must be under way at the drain";
    EXPECT_EQ(server_->Terminate(), 0);
    server_ = std::make_unique<ServerProcess>(Path("data"), args);
    ASSERT_TRUE(server_->Start()) << server_->log();
    job = WaitTerminal(id, 60.0);
    EXPECT_EQ(job.state(), v1::SUCCEEDED) << server_->log();
    EXPECT_EQ(job.attempts(), 2);
    EXPECT_NE(server_->log().find(shear ? "resumed after its specimen stage"
                                        : "taken from its checkpoints"),
              std::string::npos)
        << server_->log();
    const std::string file = "/jobs/" + id.substr(5) + "/result.h5";
    EXPECT_EQ(CompareResultFiles(Path("reference") + file, Path("data") + file), "") << id;
    server_->Kill();
  }
}

// kill -9 within a stage: a specimen job in its consolidation, a shear test in its shear stage
// and a campaign in its second test's shear stage, each killed right after a checkpoint within
// that stage. After the restart each goes on from that checkpoint (the log names the stage and
// the step, which is the job's checkpoint_step at the kill, not 0) and its result equals the
// uninterrupted run's bit for bit.
TEST_F(FaultsE2E, LabJobsKilledWithinAStageResumeFromItsCheckpointWithTheSameResults) {
  const std::string box =
      R"("particle_count": 12, "box_size_m": {"x": 0.006, "y": 0.006, "z": 0.01}, "wall_speed_m_s": 0.5)";
  struct Case {
    std::string id;
    std::string json;
    std::string stage;  // the stage to kill it in
    int test = 0;       // campaign: the test (1-based) to kill it in
    std::string resumed;  // what the log says after the restart
  };
  const std::vector<Case> cases = {
      {"jobs/kill-specimen", "{\"specimen\": {" + box + "}}", "consolidation", 0,
       "resumed its consolidation stage from its checkpoint at step "},
      {"jobs/kill-shear",
       "{\"shear_test\": {\"specimen\": {" + box + "}, \"shear\": {\"max_shear_ratio\": 0.01}}}",
       "shear", 0, "resumed its shear stage from its checkpoint at step "},
      {"jobs/kill-campaign",
       "{\"campaign\": {\"specimen\": {" + box +
           "}, \"normal_stresses_pa\": [25000, 50000], \"shear\": {\"max_shear_ratio\": 0.01}}}",
       "shear", 2, "resumed its shear stage (test 2) from its checkpoint at step "}};
  auto submit = [&](const Case& c) {
    v1::SubmitJobRequest req;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(c.json, req.mutable_spec()).ok()) << c.json;
    req.set_job_id(c.id);
    grpc::ClientContext ctx;
    v1::Job job;
    return server_->Jobs()->SubmitJob(&ctx, req, &job);
  };
  // Uninterrupted, on one server (checkpoints within stages at the default 30 s: none).
  server_ = std::make_unique<ServerProcess>(Path("reference"), std::vector<std::string>{});
  ASSERT_TRUE(server_->Start()) << server_->log();
  for (const Case& c : cases) ASSERT_TRUE(submit(c).ok());
  for (const Case& c : cases) {
    ASSERT_EQ(WaitTerminal(c.id, 60.0).state(), v1::SUCCEEDED) << c.id << "\n" << server_->log();
  }
  server_->Kill();

  const std::vector<std::string> args = {"--checkpoint-interval", "0.05", "--progress-interval",
                                         "0.01"};
  for (const Case& c : cases) {
    server_ = std::make_unique<ServerProcess>(Path("data"), args);
    ASSERT_TRUE(server_->Start()) << server_->log();
    ASSERT_TRUE(submit(c).ok());
    // In the stage (and test), then a checkpoint saved within it: kill -9.
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    std::int64_t seen = -1;
    v1::Job job;
    for (job = Get(c.id); Clock::now() < deadline && job.state() != v1::SUCCEEDED; job = Get(c.id)) {
      const bool in_stage = job.progress().stage() == c.stage &&
                            (c.test == 0 || job.progress().test_index() == c.test);
      if (in_stage && seen < 0) seen = job.checkpoint_step();
      if (in_stage && job.checkpoint_step() != seen) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_EQ(job.state(), v1::RUNNING) << c.id << ": the stage must be under way at the kill";
    const std::int64_t checkpoint = job.checkpoint_step();
    ASSERT_GT(checkpoint, 0);
    server_->Kill();
    server_ = std::make_unique<ServerProcess>(Path("data"), args);
    ASSERT_TRUE(server_->Start()) << server_->log();
    job = WaitTerminal(c.id, 60.0);
    EXPECT_EQ(job.state(), v1::SUCCEEDED) << server_->log();
    EXPECT_EQ(job.attempts(), 2);
    // It went on from a checkpoint within the stage: the one seen at the kill, or a later one
    // saved before the kill landed.
    const std::string log = server_->log();
    const size_t at = log.find(c.id + ": " + c.resumed);
    ASSERT_NE(at, std::string::npos) << log;
    const std::int64_t from = std::stoll(log.substr(at + c.id.size() + 2 + c.resumed.size()));
    EXPECT_GE(from, checkpoint) << log;
    if (c.stage == "shear") {
      EXPECT_NE(log.find(c.id + ": resumed after its specimen stage"), std::string::npos) << log;
    }
    if (c.test == 2) {
      EXPECT_NE(log.find(c.id + ": 1 finished campaign test(s) taken from their checkpoints"),
                std::string::npos)
          << log;
    }
    const std::string file = "/jobs/" + c.id.substr(5) + "/result.h5";
    EXPECT_EQ(CompareResultFiles(Path("reference") + file, Path("data") + file), "") << c.id;
    std::printf("%s: killed in its %s stage%s after the checkpoint at step %lld; resumed from "
                "step %lld, result equal\n",
                c.id.c_str(), c.stage.c_str(), c.test == 2 ? " (test 2)" : "",
                static_cast<long long>(checkpoint), static_cast<long long>(from));
    server_->Kill();
  }
}

}  // namespace
}  // namespace graindem::testing
