// The client side of graindemd: `graindem submit | status | list | watch | cancel | fetch`.
// Every command takes --server, --token (or GRAINDEM_SERVER / GRAINDEM_TOKEN), --tls-ca and
// --json (machine-readable output). Exit codes (also in docs/service.md):
//   0 ok (watch: job SUCCEEDED)     1 other error                 2 invalid argument
//   3 not found                     4 failed precondition         5 job cancelled
//   6 job failed                    7 server unavailable          8 unauthenticated
//   9 resource exhausted            10 out of range               11 digest mismatch
#pragma once

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "client/lab_submit.h"

namespace graindem::client {

struct ConnectionOptions {
  std::string server;   // host:port
  std::string token;    // bearer token; empty → none
  std::string tls_ca;   // PEM file; non-empty → TLS
  bool json = false;
  double timeout_s = 30.0;  // per unary call [s]
};

// --server, --token, --tls-ca, --json, --timeout on `cmd`; defaults from the environment.
void AddConnectionOptions(CLI::App* cmd, ConnectionOptions& c);
ConnectionOptions ConnectionFromEnvironment();

// The pieces every service command shares (also used by `graindem templates list | get | create
// | delete`, client/templates_service_commands.h).
// A channel to c.server (TLS when c.tls_ca is set).
std::shared_ptr<grpc::Channel> OpenChannel(const ConnectionOptions& c);
// The bearer token and, with `deadline`, the per-call deadline c.timeout_s (and
// wait_for_ready: a server that is not up yet is waited for within it).
void PrepareContext(grpc::ClientContext& ctx, const ConnectionOptions& c, bool deadline);
// A unary call repeated until answered or c.timeout_s from now: each try on a fresh channel
// (no reconnect backoff left over from a server that went away) with wait_for_ready, so a
// server that is restarting is waited for rather than reported UNAVAILABLE; an UNAVAILABLE
// answer (the server went away during the call, or it is draining) is tried again after 0.1 s,
// 0.2 s, … (at most 1 s apart) until the deadline. `call` gets the channel and a context with
// the token and the deadline. Only for calls that are safe to repeat.
grpc::Status CallOnFreshChannels(
    const ConnectionOptions& c,
    const std::function<grpc::Status(const std::shared_ptr<grpc::Channel>&, grpc::ClientContext&)>& call);
// The exit code of a gRPC status (the table above; OK → 0).
int ExitCodeForRpc(grpc::StatusCode code);
// Prints "error: CODE: message" to stderr; returns ExitCodeForRpc(s.error_code()).
int ReportRpcError(const grpc::Status& s);
// The exit code of a finished job: 0 SUCCEEDED, 5 CANCELLED, 6 FAILED (0 while not finished).
int ExitCodeForJob(const v1::Job& job);
// A message as JSON with the proto field names (one line).
std::string MessageToJsonLine(const google::protobuf::Message& m);
// "cli-" and 16 random hex digits: the request id of a call that gives none.
std::string RandomRequestId();
// Follows `job_name` (jobs/{id}) until it ends, printing progress (a bar on a terminal, plain
// lines when piped, JSON updates with c.json) and then the job. `last` (if not null) receives
// the final job. Returns ExitCodeForJob of it, or the exit code of the failed stream.
int WatchJobUntilDone(const ConnectionOptions& c, const std::string& job_name,
                      double force_chain_interval_s, v1::Job* last);

// Downloads the result file of `job` (jobs/{id} or {id}) to `output` (resumable through
// `output`.part, SHA-256 verified; `max_bytes` > 0 stops early). Prints one line; returns the
// exit code (0 ok). Used by `graindem fetch` and `graindem report jobs/ID`.
int FetchResult(const ConnectionOptions& connection, const std::string& job,
                const std::string& output, std::int64_t max_bytes);

class ServiceCommands {
 public:
  explicit ServiceCommands(CLI::App& app);
  ServiceCommands(const ServiceCommands&) = delete;
  ServiceCommands& operator=(const ServiceCommands&) = delete;

  bool Selected() const;
  int Run() const;

 private:
  int Submit() const;
  int Status() const;
  int List() const;
  int Watch(const std::string& name) const;
  int Cancel() const;
  int Fetch() const;

  ConnectionOptions connection_;
  CLI::App* submit_ = nullptr;
  CLI::App* status_ = nullptr;
  CLI::App* list_ = nullptr;
  CLI::App* watch_ = nullptr;
  CLI::App* cancel_ = nullptr;
  CLI::App* fetch_ = nullptr;
  std::string scene_path_, request_id_, job_id_, display_name_;
  bool submit_watch_ = false;
  LabFlags lab_;
  std::string name_;
  std::vector<std::string> states_, kinds_;
  int page_size_ = 50;
  bool all_pages_ = false;
  std::string page_token_;
  double force_chain_interval_s_ = 0.0;
  std::string output_;
  std::int64_t max_bytes_ = 0;
};

}  // namespace graindem::client
