// A real graindemd process for end-to-end tests: started on a free loopback port (port 0,
// read back from --port-file), stopped with SIGTERM or killed with SIGKILL. Every wait is
// bounded in time.
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "graindem/v1/jobs.grpc.pb.h"
#include "graindem/v1/templates.grpc.pb.h"
#include "tests/support/run_command.h"

namespace graindem::testing {

class ServerProcess {
 public:
  ServerProcess(std::string data_dir, std::vector<std::string> extra_args);
  ~ServerProcess();  // SIGKILL if still running
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // Before Start: run graindemd through this command (e.g. unshare … sh -c '… exec "$0" "$@"'),
  // keep the job store in `store_dir` instead of the data dir (the port file and log stay in
  // the data dir), listen on `listen` (default 127.0.0.1:0; the tests connect to loopback), and
  // connect with these credentials (default insecure).
  void SetCommandPrefix(std::vector<std::string> prefix) { prefix_ = std::move(prefix); }
  void SetStoreDir(std::string store_dir) { store_dir_ = std::move(store_dir); }
  void SetListen(std::string listen) { listen_ = std::move(listen); }
  void SetCredentials(std::shared_ptr<grpc::ChannelCredentials> c) { credentials_ = std::move(c); }
  // Starts and waits (≤ 10 s) until the health service answers. False on failure.
  bool Start();
  void Kill();            // SIGKILL, then reap
  int Terminate();        // SIGTERM, wait ≤ 10 s; returns the exit status (−1 on timeout)
  const std::string& address() const { return address_; }
  pid_t pid() const { return pid_; }
  std::string log() const;

  std::unique_ptr<v1::Jobs::Stub> Jobs() const;
  std::unique_ptr<v1::Templates::Stub> Templates() const;

 private:
  std::shared_ptr<grpc::Channel> Channel() const;

  std::string data_dir_;
  std::vector<std::string> extra_args_;
  std::vector<std::string> prefix_;
  std::string store_dir_;
  std::string listen_ = "127.0.0.1:0";
  std::shared_ptr<grpc::ChannelCredentials> credentials_;
  std::string address_;
  pid_t pid_ = -1;
};

// Runs the real graindem client; output is stdout and stderr together.
using CliResult = CommandResult;
// The real graindem client with these arguments.
CliResult RunClient(const std::string& args);

}  // namespace graindem::testing
