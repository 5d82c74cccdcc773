#include "client/service_commands.h"

#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "engine/io/xdmf.h"
#include "graindem/v1/jobs.grpc.pb.h"
#include "graindem/v1/templates.grpc.pb.h"
#include "server/sha256.h"

namespace graindem::client {

namespace {

namespace fs = std::filesystem;

constexpr int kExitOther = 1, kExitInvalid = 2, kExitNotFound = 3, kExitPrecondition = 4,
              kExitCancelled = 5, kExitJobFailed = 6, kExitUnavailable = 7,
              kExitUnauthenticated = 8, kExitExhausted = 9, kExitOutOfRange = 10,
              kExitDigest = 11;

int ExitCodeFor(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK: return 0;
    case grpc::StatusCode::INVALID_ARGUMENT: return kExitInvalid;
    case grpc::StatusCode::NOT_FOUND: return kExitNotFound;
    case grpc::StatusCode::ALREADY_EXISTS: return kExitInvalid;
    case grpc::StatusCode::FAILED_PRECONDITION: return kExitPrecondition;
    case grpc::StatusCode::CANCELLED: return kExitCancelled;
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED: return kExitUnavailable;
    case grpc::StatusCode::UNAUTHENTICATED: return kExitUnauthenticated;
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return kExitExhausted;
    case grpc::StatusCode::OUT_OF_RANGE: return kExitOutOfRange;
    case grpc::StatusCode::DATA_LOSS: return kExitDigest;
    default: return kExitOther;
  }
}

const char* CodeName(grpc::StatusCode code) {
  static const char* const kNames[] = {
      "OK", "CANCELLED", "UNKNOWN", "INVALID_ARGUMENT", "DEADLINE_EXCEEDED", "NOT_FOUND",
      "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
      "ABORTED", "OUT_OF_RANGE", "UNIMPLEMENTED", "INTERNAL", "UNAVAILABLE", "DATA_LOSS",
      "UNAUTHENTICATED"};
  const int k = static_cast<int>(code);
  return k >= 0 && k <= 16 ? kNames[k] : "UNKNOWN";
}

int Report(const grpc::Status& s) {
  std::fprintf(stderr, "error: %s: %s\n", CodeName(s.error_code()),
               s.error_message().c_str());
  return ExitCodeFor(s.error_code());
}

std::string ToJson(const google::protobuf::Message& m) {
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  std::string out;
  (void)google::protobuf::util::MessageToJsonString(m, &out, o);
  return out;
}

std::string JobName(const std::string& given) {
  return given.rfind("jobs/", 0) == 0 ? given : "jobs/" + given;
}

void Prepare(grpc::ClientContext& ctx, const ConnectionOptions& c, bool deadline) {
  if (!c.token.empty()) ctx.AddMetadata("authorization", "Bearer " + c.token);
  if (deadline) {
    ctx.set_deadline(std::chrono::system_clock::now() +
                     std::chrono::milliseconds(static_cast<long long>(c.timeout_s * 1000.0)));
    ctx.set_wait_for_ready(true);  // a server not up yet is waited for, within the deadline
  }
}

std::chrono::system_clock::time_point DeadlineIn(double seconds) {
  return std::chrono::system_clock::now() +
         std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

// A unary Jobs call through CallOnFreshChannels (service_commands.h).
template <class Call>
grpc::Status CallUntilAnswered(const ConnectionOptions& c, Call&& call) {
  return CallOnFreshChannels(
      c, [&](const std::shared_ptr<grpc::Channel>& channel, grpc::ClientContext& ctx) {
        auto stub = v1::Jobs::NewStub(channel);
        return call(*stub, ctx);
      });
}

// A fresh channel that is connected, waiting ≤ c.timeout_s for the server; null when it is not
// reachable by then.
std::shared_ptr<grpc::Channel> ConnectedChannel(const ConnectionOptions& c) {
  auto channel = OpenChannel(c);
  if (!channel->WaitForConnected(DeadlineIn(c.timeout_s))) return nullptr;
  return channel;
}

const char* StateText(v1::JobState s) { return v1::JobState_Name(s).c_str(); }

bool IsTerminalState(v1::JobState s) {
  return s == v1::SUCCEEDED || s == v1::FAILED || s == v1::CANCELLED;
}

int ExitForJob(const v1::Job& job) {
  switch (job.state()) {
    case v1::SUCCEEDED: return 0;
    case v1::CANCELLED: return kExitCancelled;
    case v1::FAILED: return kExitJobFailed;
    default: return 0;
  }
}

void PrintJob(const v1::Job& j) {
  const v1::Progress& p = j.progress();
  if (j.kind() == v1::JOB_KIND_SCENE) {
    std::printf("%s  %s  %s  step %lld/%lld  t = %.6g s of %.6g s  (%.1f %%)", j.name().c_str(),
                StateText(j.state()), p.stage().c_str(), static_cast<long long>(p.step()),
                static_cast<long long>(p.total_steps()), p.simulated_time_s(), p.duration_s(),
                100.0 * p.fraction());
  } else {  // laboratory jobs: several stages, each with its own step count
    std::printf("%s  %s  %s  (%.1f %%)", j.name().c_str(), StateText(j.state()),
                p.stage().c_str(), 100.0 * p.fraction());
  }
  if (j.state() == v1::RUNNING && j.kind() != v1::JOB_KIND_SCENE) {
    const std::string steps = LabStepsText(p);
    std::printf("  %s%s%s  ETA %s", LabProgressText(j).c_str(), steps.empty() ? "" : "  ",
                steps.c_str(), DurationText(p.eta_s()).c_str());
  } else if (j.state() == v1::RUNNING) {
    std::printf("  kinetic energy %.4e J  ETA %.1f s", p.kinetic_energy_j(), p.eta_s());
  }
  std::printf("\n");
  if (!j.display_name().empty()) std::printf("  name: %s\n", j.display_name().c_str());
  if (j.has_error() && j.error().code() != 0) {
    std::printf("  error: %s: %s\n",
                CodeName(static_cast<grpc::StatusCode>(j.error().code())),
                j.error().message().c_str());
  }
  if (j.state() == v1::SUCCEEDED && j.kind() == v1::JOB_KIND_TEMPLATE) {
    // A template library (docs/template-library.md): no bodies, steps or simulated time.
    const v1::ResultInfo& r = j.result();
    std::printf("  result: %s, %lld bytes, sha256 %s; compute %.3f s\n  templates:",
                r.file_name().c_str(), static_cast<long long>(r.size_bytes()),
                r.sha256_hex().c_str(), r.compute_time_s());
    for (const std::string& t : r.template_names()) std::printf(" %s", t.c_str());
    std::printf("\n");
  } else if (j.state() == v1::SUCCEEDED) {
    const v1::ResultInfo& r = j.result();
    std::printf("  result: %s, %lld bytes, sha256 %s; %d bodies, %lld steps, t = %.6g s, "
                "kinetic energy %.4e J, compute %.3f s\n",
                r.file_name().c_str(), static_cast<long long>(r.size_bytes()),
                r.sha256_hex().c_str(), r.bodies(), static_cast<long long>(r.steps()),
                r.simulated_time_s(), r.kinetic_energy_final_j(), r.compute_time_s());
    if (j.kind() != v1::JOB_KIND_SCENE) std::printf("  figures: %s\n", LabResultText(j).c_str());
    if (!r.time_step_rule().empty()) std::printf("  time step: %s\n", r.time_step_rule().c_str());
  }
}

}  // namespace

std::shared_ptr<grpc::Channel> OpenChannel(const ConnectionOptions& c) {
  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
  if (!c.tls_ca.empty()) {
    std::ifstream in(c.tls_ca);
    std::stringstream pem;
    pem << in.rdbuf();
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = pem.str();
    creds = grpc::SslCredentials(ssl);
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  // A restarting server is back within a second or so: retry the connection soon.
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  return grpc::CreateCustomChannel(c.server, creds, args);
}

void PrepareContext(grpc::ClientContext& ctx, const ConnectionOptions& c, bool deadline) {
  Prepare(ctx, c, deadline);
}

grpc::Status CallOnFreshChannels(
    const ConnectionOptions& c,
    const std::function<grpc::Status(const std::shared_ptr<grpc::Channel>&, grpc::ClientContext&)>& call) {
  const auto deadline = DeadlineIn(c.timeout_s);
  grpc::Status s;
  for (int attempt = 0;; ++attempt) {
    grpc::ClientContext ctx;
    Prepare(ctx, c, false);
    ctx.set_deadline(deadline);
    ctx.set_wait_for_ready(true);
    s = call(OpenChannel(c), ctx);
    if (s.error_code() != grpc::StatusCode::UNAVAILABLE) return s;
    const auto pause = std::chrono::milliseconds(std::min(1000, 100 << std::min(attempt, 4)));
    if (std::chrono::system_clock::now() + pause >= deadline) return s;
    std::this_thread::sleep_for(pause);
  }
}

int ExitCodeForRpc(grpc::StatusCode code) { return ExitCodeFor(code); }

int ReportRpcError(const grpc::Status& s) { return Report(s); }

int ExitCodeForJob(const v1::Job& job) { return ExitForJob(job); }

std::string MessageToJsonLine(const google::protobuf::Message& m) { return ToJson(m); }

std::string RandomRequestId() {
  std::mt19937_64 rng(std::random_device{}());
  char id[40];
  std::snprintf(id, sizeof(id), "cli-%016llx", static_cast<unsigned long long>(rng()));
  return id;
}

void AddConnectionOptions(CLI::App* cmd, ConnectionOptions& c) {
  cmd->add_option("--server", c.server, "graindemd address host:port (env GRAINDEM_SERVER)");
  cmd->add_option("--token", c.token, "bearer token (env GRAINDEM_TOKEN)");
  cmd->add_option("--tls-ca", c.tls_ca, "PEM root certificates: connect with TLS")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", c.json, "machine-readable JSON output");
  cmd->add_option("--timeout", c.timeout_s, "deadline of each call [s]")->check(CLI::PositiveNumber);
}

ConnectionOptions ConnectionFromEnvironment() {
  ConnectionOptions c;
  const char* server = std::getenv("GRAINDEM_SERVER");
  c.server = server != nullptr ? server : "127.0.0.1:50051";
  const char* token = std::getenv("GRAINDEM_TOKEN");
  if (token != nullptr) c.token = token;
  return c;
}

ServiceCommands::ServiceCommands(CLI::App& app) {
  connection_ = ConnectionFromEnvironment();

  submit_ = app.add_subcommand("submit",
                               "submit a job to graindemd: a scene (graindem.v1.Scene JSON), a job "
                               "spec (graindem.v1.JobSpec JSON), or --shear-test / --specimen / "
                               "--campaign with flags");
  submit_->add_option("file", scene_path_, "scene or job spec JSON file")->check(CLI::ExistingFile);
  AddLabFlags(submit_, lab_);
  submit_->add_option("--request-id", request_id_,
                      "idempotency key: resubmitting with it returns the same job (default: random)");
  submit_->add_option("--job-id", job_id_, "job id to use (jobs/{id}, [a-z0-9-])");
  submit_->add_option("--name", display_name_, "display name");
  submit_->add_flag("--watch", submit_watch_, "watch the job until it ends");
  status_ = app.add_subcommand("status", "show a job");
  status_->add_option("job", name_, "job name (jobs/{id} or {id})")->required();
  list_ = app.add_subcommand("list", "list jobs, newest first");
  list_->add_option("--state", states_, "only these states (QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED)");
  list_->add_option("--kind", kinds_, "only these kinds (JOB_KIND_SCENE, ...)");
  list_->add_option("--page-size", page_size_, "jobs per page")->check(CLI::Range(1, 1000));
  list_->add_option("--page-token", page_token_, "continue from a previous page");
  list_->add_flag("--all", all_pages_, "fetch every page");
  watch_ = app.add_subcommand("watch", "follow a job's progress until it ends");
  watch_->add_option("job", name_, "job name")->required();
  watch_->add_option("--force-chains", force_chain_interval_s_,
                     "force-chain snapshot every this much simulated time [s] (0: none)")
      ->check(CLI::NonNegativeNumber);
  cancel_ = app.add_subcommand("cancel", "cancel a queued or running job");
  cancel_->add_option("job", name_, "job name")->required();
  fetch_ = app.add_subcommand("fetch", "download a job's result file (resumes, verifies SHA-256)");
  fetch_->add_option("job", name_, "job name")->required();
  fetch_->add_option("-o,--output", output_, "file to write")->required();
  fetch_->add_option("--max-bytes", max_bytes_,
                     "stop after this many bytes, keeping OUTPUT.part to resume later (0: all)")
      ->check(CLI::NonNegativeNumber);
  for (CLI::App* cmd : {submit_, status_, list_, watch_, cancel_, fetch_}) {
    AddConnectionOptions(cmd, connection_);
  }
}

bool ServiceCommands::Selected() const {
  for (const CLI::App* cmd : {submit_, status_, list_, watch_, cancel_, fetch_}) {
    if (cmd->parsed()) return true;
  }
  return false;
}

int ServiceCommands::Run() const {
  if (submit_->parsed()) return Submit();
  if (status_->parsed()) return Status();
  if (list_->parsed()) return List();
  if (watch_->parsed()) return Watch(JobName(name_));
  if (cancel_->parsed()) return Cancel();
  if (fetch_->parsed()) return Fetch();
  return kExitOther;
}

namespace {

// --template builtin: every clump template of the server's built-in library (ListTemplates:
// kind clump, library "builtin:<file>"), named one by one in the spec, so the job records the
// shapes it used. Other names are kept as given.
grpc::Status ExpandBuiltinTemplates(const ConnectionOptions& connection,
                                    std::vector<std::string>* names) {
  if (std::find(names->begin(), names->end(), "builtin") == names->end()) return grpc::Status::OK;
  std::vector<std::string> builtin;
  v1::ListTemplatesRequest request;
  request.set_page_size(1000);
  for (int page = 0; page < 100000; ++page) {
    v1::ListTemplatesResponse response;
    grpc::Status s = CallOnFreshChannels(
        connection, [&](const std::shared_ptr<grpc::Channel>& channel, grpc::ClientContext& ctx) {
          return v1::Templates::NewStub(channel)->ListTemplates(&ctx, request, &response);
        });
    if (!s.ok()) return s;
    for (const v1::ShapeTemplate& t : response.templates()) {
      if (t.kind() == v1::TEMPLATE_KIND_CLUMP && t.library().rfind("builtin:", 0) == 0) {
        builtin.push_back(t.name());
      }
    }
    if (response.next_page_token().empty()) break;
    request.set_page_token(response.next_page_token());
  }
  if (builtin.empty()) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "--template builtin: the server has no built-in clump templates "
                        "(graindemd --builtin-templates)");
  }
  std::vector<std::string> out;
  for (const std::string& n : *names) {
    if (n == "builtin") {
      out.insert(out.end(), builtin.begin(), builtin.end());
    } else {
      out.push_back(n);
    }
  }
  *names = std::move(out);
  return grpc::Status::OK;
}

}  // namespace

int ServiceCommands::Submit() const {
  v1::SubmitJobRequest request;
  std::string display = display_name_;
  if (lab_.any()) {
    std::string error;
    LabFlags lab = lab_;
    if (!scene_path_.empty()) {
      error = "give a file or --shear-test / --specimen / --campaign, not both";
    } else if (grpc::Status s = ExpandBuiltinTemplates(connection_, &lab.templates); !s.ok()) {
      return Report(s);
    } else {
      LabSpecFromFlags(lab, request.mutable_spec(), &error);  // sets `error` when it fails
    }
    if (!error.empty()) {
      std::fprintf(stderr, "error: submit: %s\n", error.c_str());
      return kExitInvalid;
    }
    if (display.empty()) display = lab_.campaign ? "campaign" : lab_.specimen ? "specimen" : "shear test";
  } else {
    if (scene_path_.empty()) {
      std::fprintf(stderr, "error: submit: give a scene or job spec JSON file, or --shear-test / "
                           "--specimen / --campaign (see --help)\n");
      return kExitInvalid;
    }
    std::ifstream in(scene_path_, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!ParseLabJobSpec(text.str(), request.mutable_spec())) {
      request.mutable_spec()->Clear();
      request.mutable_spec()->set_scene_json(text.str());
    }
    if (display.empty()) display = fs::path(scene_path_).filename().string();
  }
  if (!display_name_.empty() || request.spec().display_name().empty()) {
    request.mutable_spec()->set_display_name(display);
  }
  request.set_request_id(request_id_.empty() ? RandomRequestId() : request_id_);
  if (!job_id_.empty()) request.set_job_id(JobName(job_id_));
  v1::Job job;
  // Retries of an unanswered call are safe: the request id makes them idempotent.
  grpc::Status s = CallUntilAnswered(connection_, [&](v1::Jobs::Stub& stub, grpc::ClientContext& ctx) {
    return stub.SubmitJob(&ctx, request, &job);
  });
  if (!s.ok()) return Report(s);
  if (connection_.json) {
    job.clear_spec();
    std::printf("%s\n", ToJson(job).c_str());
  } else {
    std::printf("%s %s (request id %s)\n", job.name().c_str(), StateText(job.state()),
                job.request_id().c_str());
  }
  std::fflush(stdout);
  return submit_watch_ ? Watch(job.name()) : 0;
}

int ServiceCommands::Status() const {
  v1::GetJobRequest request;
  request.set_name(JobName(name_));
  v1::Job job;
  if (grpc::Status s = CallUntilAnswered(connection_, [&](v1::Jobs::Stub& stub, grpc::ClientContext& ctx) {
        return stub.GetJob(&ctx, request, &job);
      });
      !s.ok()) {
    return Report(s);
  }
  if (connection_.json) {
    std::printf("%s\n", ToJson(job).c_str());
  } else {
    PrintJob(job);
  }
  return 0;
}

int ServiceCommands::List() const {
  v1::ListJobsRequest request;
  request.set_page_size(page_size_);
  request.set_page_token(page_token_);
  for (const std::string& st : states_) {
    v1::JobState v;
    if (!v1::JobState_Parse(st, &v)) {
      std::fprintf(stderr, "error: --state %s: not a job state\n", st.c_str());
      return kExitInvalid;
    }
    request.add_states(v);
  }
  for (const std::string& k : kinds_) {
    v1::JobKind v;
    if (!v1::JobKind_Parse(k, &v)) {
      std::fprintf(stderr, "error: --kind %s: not a job kind\n", k.c_str());
      return kExitInvalid;
    }
    request.add_kinds(v);
  }
  for (int page = 0; page < 100000; ++page) {
    v1::ListJobsResponse response;
    if (grpc::Status s = CallUntilAnswered(connection_, [&](v1::Jobs::Stub& stub, grpc::ClientContext& ctx) {
          return stub.ListJobs(&ctx, request, &response);
        });
        !s.ok()) {
      return Report(s);
    }
    if (connection_.json) {
      std::printf("%s\n", ToJson(response).c_str());
    } else {
      for (const v1::Job& j : response.jobs()) {
        std::printf("%-24s %-10s %5.1f %%  %s\n", j.name().c_str(), StateText(j.state()),
                    100.0 * j.progress().fraction(), j.display_name().c_str());
      }
      if (!all_pages_ && !response.next_page_token().empty()) {
        std::printf("next page: --page-token %s\n", response.next_page_token().c_str());
      }
    }
    if (!all_pages_ || response.next_page_token().empty()) break;
    request.set_page_token(response.next_page_token());
  }
  return 0;
}

int ServiceCommands::Watch(const std::string& name) const {
  return WatchJobUntilDone(connection_, name, force_chain_interval_s_, nullptr);
}

int WatchJobUntilDone(const ConnectionOptions& connection, const std::string& name,
                      double force_chain_interval_s, v1::Job* final_job) {
  v1::WatchJobRequest request;
  request.set_name(name);
  request.set_force_chain_interval_s(force_chain_interval_s);
  const bool tty = !connection.json && ::isatty(STDOUT_FILENO) != 0;
  v1::JobUpdate update;
  v1::Job last;
  std::string last_line, last_where;
  std::chrono::steady_clock::time_point last_print{};
  grpc::Status s;
  auto last_heard = std::chrono::steady_clock::now();
  // A stream broken by a server restart (UNAVAILABLE before the job ended) is opened again on a
  // fresh channel once the server answers, waiting ≤ --timeout each time.
  for (bool ended = false; !ended;) {
    std::shared_ptr<grpc::Channel> channel = ConnectedChannel(connection);
    if (!channel) {
      s = {grpc::StatusCode::UNAVAILABLE, "cannot reach " + connection.server + " within " +
                                              std::to_string(connection.timeout_s) + " s"};
      break;
    }
    auto stub = v1::Jobs::NewStub(channel);
    grpc::ClientContext ctx;
    Prepare(ctx, connection, false);
    auto reader = stub->WatchJob(&ctx, request);
    while (reader->Read(&update)) {
      last = update.job();
      last_heard = std::chrono::steady_clock::now();
      const v1::Progress& p = last.progress();
      if (connection.json) {
        std::printf("%s\n", ToJson(update).c_str());
      } else if (tty && last.kind() != v1::JOB_KIND_SCENE) {
        // The time left first, then the steps and the stage's figures, cut to the terminal's
        // width (a wrapped line would not be redrawn in place); \033[K clears the rest.
        const int width = 20;
        const int filled = static_cast<int>(p.fraction() * width);
        char head[96];
        std::snprintf(head, sizeof head, "[%s%s] %5.1f %%  ETA %s  ",
                      std::string(static_cast<size_t>(filled), '#').c_str(),
                      std::string(static_cast<size_t>(width - filled), ' ').c_str(),
                      100.0 * p.fraction(), DurationText(p.eta_s()).c_str());
        const std::string steps = LabStepsText(p);
        std::string line = head + (steps.empty() ? "" : steps + "  ") + LabProgressText(last);
        winsize ws{};
        const size_t columns =
            ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 ? ws.ws_col : 120;
        if (line.size() >= columns) line.resize(columns - 1);
        std::printf("\r%s\033[K", line.c_str());
      } else if (tty) {
        const int width = 30;
        const int filled = static_cast<int>(p.fraction() * width);
        std::printf("\r[%s%s] %5.1f %%  t = %.4g s  KE %.3e J  ETA %.1f s  %s   ",
                    std::string(static_cast<size_t>(filled), '#').c_str(),
                    std::string(static_cast<size_t>(width - filled), ' ').c_str(),
                    100.0 * p.fraction(), p.simulated_time_s(), p.kinetic_energy_j(), p.eta_s(),
                    StateText(last.state()));
      } else {
        std::string line;
        bool due = true;
        if (last.kind() != v1::JOB_KIND_SCENE) {
          // A laboratory job's figures change with every update: a line a second at most, and
          // one at every change of stage, phase or state.
          line = LabJobLine(last);
          const std::string where = StateText(last.state()) + p.stage() + p.phase() +
                                    std::to_string(p.test_index());
          const auto now = std::chrono::steady_clock::now();
          due = where != last_where || now - last_print >= std::chrono::seconds(1);
          if (due) {
            last_where = where;
            last_print = now;
          }
        } else {
          char b[256];
          std::snprintf(b, sizeof(b),
                        "%s %s step %lld/%lld t = %.6g s fraction %.3f kinetic energy %.4e J",
                        last.name().c_str(), StateText(last.state()),
                        static_cast<long long>(p.step()), static_cast<long long>(p.total_steps()),
                        p.simulated_time_s(), p.fraction(), p.kinetic_energy_j());
          line = b;
        }
        if (due && line != last_line) std::printf("%s\n", line.c_str());
        if (due) last_line = line;
      }
      if (update.has_force_chains() && !connection.json) {
        const v1::ForceChainSnapshot& f = update.force_chains();
        std::printf("%sforce chains at t = %.6g s: %d contacts, %d strong (mean normal force %.4e N)\n",
                    tty ? "\n" : "", f.simulated_time_s(), f.contact_count(), f.strong_size(),
                    f.mean_normal_force_n());
      }
      std::fflush(stdout);
    }
    s = reader->Finish();
    // This client never cancels the stream: CANCELLED too is the server going away.
    const bool broken = s.error_code() == grpc::StatusCode::UNAVAILABLE ||
                        s.error_code() == grpc::StatusCode::CANCELLED;
    const double quiet_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_heard).count();
    ended = !broken || IsTerminalState(last.state()) || quiet_s > connection.timeout_s;
    if (!ended) {
      if (!connection.json && !tty) {
        std::printf("%s: the server went away; waiting for it to come back\n", name.c_str());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  if (tty) std::printf("\n");
  if (!s.ok()) return Report(s);
  if (!connection.json) PrintJob(last);
  if (final_job != nullptr) *final_job = last;
  return ExitForJob(last);
}

int ServiceCommands::Cancel() const {
  v1::CancelJobRequest request;
  request.set_name(JobName(name_));
  v1::Job job;
  // Repeating a cancel is harmless: a job it already ended answers FAILED_PRECONDITION.
  if (grpc::Status s = CallUntilAnswered(connection_, [&](v1::Jobs::Stub& stub, grpc::ClientContext& ctx) {
        return stub.CancelJob(&ctx, request, &job);
      });
      !s.ok()) {
    return Report(s);
  }
  if (connection_.json) {
    job.clear_spec();
    std::printf("%s\n", ToJson(job).c_str());
  } else {
    std::printf("%s cancel requested (state %s)\n", job.name().c_str(), StateText(job.state()));
  }
  return 0;
}

int ServiceCommands::Fetch() const { return FetchResult(connection_, name_, output_, max_bytes_); }

int FetchResult(const ConnectionOptions& connection, const std::string& job,
                const std::string& output, std::int64_t max_bytes) {
  const std::string part = output + ".part";
  std::error_code ec;
  std::int64_t have = fs::exists(part, ec) ? static_cast<std::int64_t>(fs::file_size(part, ec)) : 0;
  const std::int64_t resumed_at = have;
  std::int64_t total = -1;
  std::string digest;
  std::int64_t fetched_now = 0;
  // A broken stream is resumed from what is on disk; bounded so a dead server ends the loop.
  for (int attempt = 0; attempt < 5; ++attempt) {
    std::ofstream out(part, std::ios::binary | std::ios::app);
    if (!out) {
      std::fprintf(stderr, "error: cannot write '%s'\n", part.c_str());
      return kExitOther;
    }
    // Each try on a fresh channel, once the server answers (≤ --timeout).
    std::shared_ptr<grpc::Channel> channel = ConnectedChannel(connection);
    if (!channel) break;
    auto stub = v1::Jobs::NewStub(channel);
    grpc::ClientContext ctx;
    Prepare(ctx, connection, false);
    v1::ReadResultRequest request;
    request.set_name(JobName(job));
    request.set_read_offset(have);
    if (max_bytes > 0) request.set_read_limit(std::max<std::int64_t>(1, max_bytes - fetched_now));
    auto reader = stub->ReadResult(&ctx, request);
    v1::ReadResultResponse chunk;
    while (reader->Read(&chunk)) {
      if (chunk.offset() != have) {
        ctx.TryCancel();
        break;
      }
      out.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
      have += static_cast<std::int64_t>(chunk.data().size());
      fetched_now += static_cast<std::int64_t>(chunk.data().size());
      total = chunk.total_size_bytes();
      digest = chunk.sha256_hex();
    }
    out.close();
    grpc::Status s = reader->Finish();
    if (!s.ok() && s.error_code() != grpc::StatusCode::UNAVAILABLE &&
        s.error_code() != grpc::StatusCode::CANCELLED) {
      if (s.error_code() == grpc::StatusCode::OUT_OF_RANGE) {
        std::fprintf(stderr, "note: '%s' does not match this result; remove it to start over\n",
                     part.c_str());
      }
      return Report(s);
    }
    if (s.ok()) break;
  }
  if (total < 0) {
    std::fprintf(stderr, "error: UNAVAILABLE: the download did not start\n");
    return kExitUnavailable;
  }
  if (have < total) {
    std::printf("%lld of %lld bytes in %s; run fetch again to resume\n",
                static_cast<long long>(have), static_cast<long long>(total), part.c_str());
    return max_bytes > 0 ? 0 : kExitUnavailable;
  }
  StatusOr<std::string> local = server::Sha256OfFile(part);
  if (!local.ok() || local.value() != digest) {
    std::fprintf(stderr, "error: DATA_LOSS: SHA-256 of '%s' is %s, the server's is %s; removed it\n",
                 part.c_str(), local.ok() ? local.value().c_str() : "unreadable", digest.c_str());
    fs::remove(part, ec);
    return kExitDigest;
  }
  fs::rename(part, output, ec);
  if (ec) {
    std::fprintf(stderr, "error: cannot rename to '%s': %s\n", output.c_str(), ec.message().c_str());
    return kExitOther;
  }
  // The ParaView sidecar next to the downloaded file (docs/visualisation.md).
  if (Status x = WriteXdmfSidecar(output); !x.ok()) {
    std::fprintf(stderr, "note: no XDMF sidecar: %s\n", x.message().c_str());
  }
  if (connection.json) {
    std::printf("{\"path\": \"%s\", \"size_bytes\": %lld, \"resumed_at_bytes\": %lld, \"sha256_hex\": \"%s\"}\n",
                output.c_str(), static_cast<long long>(total), static_cast<long long>(resumed_at),
                digest.c_str());
  } else {
    std::printf("%s: %lld bytes%s, sha256 %s verified\n", output.c_str(),
                static_cast<long long>(total),
                resumed_at > 0 ? (" (resumed at " + std::to_string(resumed_at) + " bytes)").c_str() : "",
                digest.c_str());
  }
  return 0;
}

}  // namespace graindem::client
