// graindem-health: asks a graindemd's gRPC health service (grpc.health.v1.Health/Check) for a
// service's status and exits 0 when it is SERVING, 1 otherwise (not serving, unreachable,
// timed out). Used by the container HEALTHCHECK and by scripts; Kubernetes uses its built-in
// gRPC probe instead. Services: "" (the process is up), "graindem.v1.Jobs" (accepting jobs).
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "server/store/atomic_file.h"

namespace {

// grpc.health.v1 messages, hand-encoded: HealthCheckRequest{string service = 1} and
// HealthCheckResponse{ServingStatus status = 1}, SERVING = 1.
std::string EncodeRequest(const std::string& service) {
  std::string out;
  if (service.empty()) return out;
  out.push_back(0x0a);
  size_t n = service.size();
  while (n >= 0x80) {
    out.push_back(static_cast<char>((n & 0x7f) | 0x80));
    n >>= 7;
  }
  out.push_back(static_cast<char>(n));
  return out + service;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graindem-health: exit 0 when graindemd reports the service SERVING"};
  std::string address = "127.0.0.1:50051";
  std::string service = "graindem.v1.Jobs";
  std::string tls_ca;
  double timeout_s = 3.0;
  app.add_option("--address", address, "graindemd address host:port");
  app.add_option("--service", service,
                 "health service name: \"\" (process up) or graindem.v1.Jobs (accepting jobs)");
  app.add_option("--tls-ca", tls_ca, "PEM file of the CA that signed the server's certificate: use TLS")
      ->check(CLI::ExistingFile);
  std::string tls_server_name;
  app.add_option("--tls-server-name", tls_server_name,
                 "the name the server's certificate must carry, where it is not the --address host");
  app.add_option("--timeout", timeout_s, "give up after this long [s]")->check(CLI::Range(0.1, 600.0));
  CLI11_PARSE(app, argc, argv);

  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!tls_ca.empty()) {
    auto ca = graindem::store::ReadWholeFile(tls_ca);
    if (!ca.ok()) {
      std::fprintf(stderr, "--tls-ca: %s\n", ca.status().message().c_str());
      return 2;
    }
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = ca.value();
    credentials = grpc::SslCredentials(ssl);
  }
  grpc::ChannelArguments args;
  if (!tls_server_name.empty()) args.SetSslTargetNameOverride(tls_server_name);
  auto channel = grpc::CreateCustomChannel(address, credentials, args);
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::milliseconds(static_cast<long>(timeout_s * 1000.0)));
  const std::string request = EncodeRequest(service);
  grpc::Slice slice(request);
  grpc::ByteBuffer send(&slice, 1);
  grpc::ByteBuffer reply;
  grpc::Status status;
  std::mutex mu;
  std::condition_variable cv;
  bool done = false;
  stub.UnaryCall(&context, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &send, &reply,
                 [&](grpc::Status s) {
                   std::lock_guard lock(mu);
                   status = std::move(s);
                   done = true;
                   cv.notify_one();
                 });
  {
    std::unique_lock lock(mu);
    cv.wait(lock, [&] { return done; });
  }
  if (!status.ok()) {
    std::fprintf(stderr, "%s: %s (%d)\n", address.c_str(), status.error_message().c_str(),
                 static_cast<int>(status.error_code()));
    return 1;
  }
  std::vector<grpc::Slice> slices;
  if (!reply.Dump(&slices).ok()) return 1;
  std::string bytes;
  for (const grpc::Slice& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  // The one field: tag 0x08, varint status.
  const bool serving = bytes.size() == 2 && bytes[0] == 0x08 && bytes[1] == 0x01;
  std::printf("%s %s: %s\n", address.c_str(), service.empty() ? "(server)" : service.c_str(),
              serving ? "SERVING" : "NOT_SERVING");
  return serving ? 0 : 1;
}
