#include "tests/e2e/server_process.h"

#include <fcntl.h>
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace graindem::testing {

namespace {

namespace fs = std::filesystem;
const std::string kServer = std::string(GRAINDEM_BINARY_DIR) + "/graindemd";
const std::string kClient = std::string(GRAINDEM_BINARY_DIR) + "/graindem";

}  // namespace

ServerProcess::ServerProcess(std::string data_dir, std::vector<std::string> extra_args)
    : data_dir_(std::move(data_dir)), extra_args_(std::move(extra_args)) {}

ServerProcess::~ServerProcess() { Kill(); }

bool ServerProcess::Start() {
  fs::create_directories(data_dir_);
  const std::string port_file = data_dir_ + "/port";
  fs::remove(port_file);
  std::vector<std::string> args = prefix_;
  args.insert(args.end(), {kServer, "--listen", listen_, "--data-dir",
                           store_dir_.empty() ? data_dir_ : store_dir_, "--port-file", port_file});
  args.insert(args.end(), extra_args_.begin(), extra_args_.end());
  const std::string log_path = data_dir_ + "/server.log";
  pid_ = fork();
  if (pid_ == 0) {
    // Only async-signal-safe calls between fork and exec (the test process has threads).
    const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log >= 0) {
      dup2(log, STDOUT_FILENO);
      dup2(log, STDERR_FILENO);
    }
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  if (pid_ < 0) return false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    std::ifstream in(port_file);
    int port = 0;
    if (in >> port && port > 0) {
      address_ = "127.0.0.1:" + std::to_string(port);
      auto channel = Channel();
      if (channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(5))) {
        return true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

void ServerProcess::Kill() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

int ServerProcess::Terminate() {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  Kill();
  return -1;
}

std::string ServerProcess::log() const {
  std::ifstream in(data_dir_ + "/server.log");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::shared_ptr<grpc::Channel> ServerProcess::Channel() const {
  return grpc::CreateChannel(address_, credentials_ ? credentials_ : grpc::InsecureChannelCredentials());
}

std::unique_ptr<v1::Jobs::Stub> ServerProcess::Jobs() const {
  return v1::Jobs::NewStub(Channel());
}
std::unique_ptr<v1::Templates::Stub> ServerProcess::Templates() const {
  return v1::Templates::NewStub(Channel());
}

CliResult RunClient(const std::string& args) { return RunCommand(kClient + " " + args); }

}  // namespace graindem::testing
