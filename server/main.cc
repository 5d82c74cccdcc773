// graindemd: the long-running graindem server. Serves graindem.v1.Jobs and graindem.v1.Templates,
// the gRPC health service and server reflection (grpcurl works). Jobs, results and checkpoints
// live in --data-dir; a restart resumes what was running. SIGTERM/SIGINT drain: running jobs
// checkpoint and stop, and continue when the server starts again.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "server/auth.h"
#include "server/blocking_pool.h"
#include "server/http/metrics.h"
#include "server/http/ops_server.h"
#include "server/job_manager.h"
#include "server/jobs_service.h"
#include "server/store/atomic_file.h"
#include "server/jobs/template_catalog.h"
#include "server/server_template_catalog.h"
#include "server/templates_service.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graindemd: graindem DEM server (jobs, template library, live progress)"};
  std::string listen = "127.0.0.1:50051";
  std::string data_dir = "graindemd-data";
  std::string token_file, port_file, tls_cert, tls_key;
  std::vector<std::string> libraries;
  graindem::server::JobManagerOptions jobs;
  int max_message_bytes = 16 << 20;
  int read_chunk_bytes = 256 << 10;
  app.add_option("--listen", listen, "address:port to bind; port 0 picks a free one (loopback by default)");
  app.add_option("--data-dir", data_dir, "folder for the job store, results, checkpoints and templates");
  app.add_option("--workers", jobs.workers, "jobs run at the same time")->check(CLI::Range(1, 256));
  app.add_option("--engine-threads", jobs.engine_threads, "engine (OpenMP) threads per job")
      ->check(CLI::Range(1, 1024));
  app.add_option("--queue-limit", jobs.queue_limit, "queued jobs beyond which SubmitJob is refused")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--max-bodies", jobs.limits.max_bodies,
                 "largest scene accepted [bodies: spheres + clumps]")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-spheres", jobs.limits.max_spheres,
                 "most member spheres accepted [spheres + every clump's members]")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-steps", jobs.limits.max_steps, "longest job accepted [time steps]")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-attempts", jobs.max_attempts,
                 "runs of a job in a row that each ended with the server down (a drain resets "
                 "the count), after which it is quarantined as FAILED")
      ->check(CLI::Range(1, 1000));
  app.add_option("--store-probe-interval", jobs.store_probe_interval_s,
                 "wall-clock time between checks that the job store can be written (a 4 KiB "
                 "durable write in --data-dir); not ready while it cannot [s]")
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--max-message-bytes", max_message_bytes, "largest request message [bytes]")
      ->check(CLI::Range(4096, 1 << 30));
  app.add_option("--read-chunk-bytes", read_chunk_bytes, "ReadResult chunk size [bytes]")
      ->check(CLI::Range(1024, 4 << 20));
  app.add_option("--checkpoint-interval", jobs.checkpoint_interval_s,
                 "wall-clock time between checkpoints of a running job [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--progress-interval", jobs.progress_interval_s,
                 "wall-clock time between live progress updates [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--templates", libraries, "template library files (graindem templates build)")
      ->check(CLI::ExistingFile);
  std::string builtin_templates = graindem::jobs::DefaultBuiltinTemplatesDir();
  app.add_option("--builtin-templates", builtin_templates,
                 "folder of the built-in template libraries (*.h5, the bundled NIST sand); "
                 "empty: plain spheres only")
      ->capture_default_str();
  app.add_option("--token-file", token_file, "file holding the bearer token clients must send")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-cert", tls_cert, "PEM certificate chain: serve TLS")->check(CLI::ExistingFile);
  app.add_option("--tls-key", tls_key, "PEM private key for --tls-cert")->check(CLI::ExistingFile);
  app.add_option("--port-file", port_file, "write the bound port here once listening");
  bool allow_insecure = false;
  app.add_flag("--allow-insecure", allow_insecure,
               "serve a non-loopback --listen without TLS and a token, or a non-loopback "
               "--metrics-listen without a token (only on a network you trust)");
  std::vector<std::string> allowed_hosts;
  app.add_option("--allowed-host", allowed_hosts,
                 "host names (besides loopback) the HTTP endpoint answers to in the Host header");
  std::string metrics_listen, metrics_port_file;
  app.add_option("--metrics-listen", metrics_listen,
                 "address:port of the HTTP endpoint for /metrics (Prometheus), /v1/jobs (JSON) "
                 "and / (dashboard); off when empty; port 0 picks a free one");
  app.add_option("--metrics-port-file", metrics_port_file,
                 "write the bound metrics port here once listening");
  app.set_config("--config", "",
                 "TOML/INI file setting any of these options by long name (data-dir = \"...\"); "
                 "flags on the command line win");
  app.allow_config_extras(CLI::config_extras_mode::error);  // a misspelt key is an error
  CLI11_PARSE(app, argc, argv);
  std::string metrics_host;
  int metrics_port = 0;
  if (!metrics_listen.empty() &&
      !graindem::server::http::SplitHostPort(metrics_listen, &metrics_host, &metrics_port)) {
    spdlog::error("--metrics-listen: '{}' is not host:port with a port in [0, 65535]",
                  metrics_listen);
    return 2;
  }
  if (tls_cert.empty() != tls_key.empty()) {
    spdlog::error("--tls-cert and --tls-key go together");
    return 2;
  }

  // Secure by default: reachable from other machines only with TLS and a token.
  {
    std::string host;
    int ignored = 0;
    const bool local = listen.rfind("unix:", 0) == 0 ||
                       (graindem::server::http::SplitHostPort(listen, &host, &ignored) &&
                        graindem::server::IsLoopbackHost(host));
    std::string missing;
    if (tls_cert.empty()) missing += "--tls-cert and --tls-key";
    if (token_file.empty()) missing += std::string(missing.empty() ? "" : ", ") + "--token-file";
    if (!local && !missing.empty() && !allow_insecure) {
      spdlog::error("--listen {}: not a loopback address, and without TLS and a token anyone who "
                    "can reach it could submit, read and cancel jobs. Give {}, or "
                    "--allow-insecure to serve it anyway on a network you trust",
                    listen, missing);
      return 2;
    }
    if (!metrics_listen.empty() && !graindem::server::IsLoopbackHost(metrics_host) &&
        token_file.empty() && !allow_insecure) {
      spdlog::error("--metrics-listen {}: not a loopback address, and without --token-file the job "
                    "feed and metrics are open to anyone who can reach it. Give --token-file, or "
                    "--allow-insecure to serve it anyway on a network you trust",
                    metrics_listen);
      return 2;
    }
    if (!local && !missing.empty()) {
      spdlog::warn("--allow-insecure: serving {} without {}", listen, missing);
    }
  }
  graindem::server::BearerAuth auth;
  if (!token_file.empty()) {
    auto a = graindem::server::BearerAuth::FromFile(token_file);
    if (!a.ok()) {
      spdlog::error("{}", a.status().message());
      return 2;
    }
    auth = a.value();
  }
  auto store = graindem::store::JobStore::Open(data_dir);
  if (!store.ok()) {
    spdlog::error("{}", store.status().message());
    return 2;
  }
  using Library = graindem::jobs::TemplateCatalog::LibraryFile;
  using Origin = graindem::jobs::TemplateCatalog::Origin;
  std::vector<Library> library_files;
  std::vector<std::string> log;
  if (builtin_templates.empty()) {
    log.push_back("no built-in template library (--builtin-templates is empty): plain spheres only");
  } else if (!std::filesystem::is_directory(builtin_templates)) {
    spdlog::error("--builtin-templates: '{}' is not a folder", builtin_templates);
    return 2;
  }
  for (const std::string& f : graindem::jobs::LibraryFilesIn(builtin_templates)) library_files.push_back({f, Origin::kBuiltin});
  for (const std::string& f : libraries) library_files.push_back({f, Origin::kServerLibrary});
  jobs.created_templates_dir = data_dir + "/templates";
  std::filesystem::create_directories(jobs.created_templates_dir);
  for (const std::string& f : graindem::jobs::LibraryFilesIn(jobs.created_templates_dir)) {
    library_files.push_back({f, Origin::kCreated});
  }
  graindem::server::ServerTemplateCatalog catalog(library_files, &log);
  jobs.catalog = &catalog;
  graindem::server::JobManager manager(std::move(store.value()), jobs, &log);
  for (const std::string& line : log) spdlog::info("{}", line);
  graindem::server::BlockingPool pool(2);
  graindem::server::JobsService jobs_service(manager, auth, pool, read_chunk_bytes);
  graindem::server::TemplatesService templates_service(catalog, manager, auth, pool);

  std::shared_ptr<grpc::ServerCredentials> credentials = grpc::InsecureServerCredentials();
  if (!tls_cert.empty()) {
    auto cert = graindem::store::ReadWholeFile(tls_cert);
    auto key = graindem::store::ReadWholeFile(tls_key);
    if (!cert.ok() || !key.ok()) {
      spdlog::error("cannot read --tls-cert / --tls-key");
      return 2;
    }
    grpc::SslServerCredentialsOptions ssl;
    ssl.pem_key_cert_pairs.push_back({key.value(), cert.value()});
    credentials = grpc::SslServerCredentials(ssl);
  }

  // Before the port opens: a SIGTERM from then on drains instead of killing the process.
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  graindem::server::http::RejectedRequests rejected;
  {
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> f;
    f.push_back(graindem::server::ReflectionGuard(auth));  // first: the others see its status
    f.push_back(rejected.InterceptorFactory());
    builder.experimental().SetInterceptorCreators(std::move(f));
  }
  int port = 0;
  builder.AddListeningPort(listen, credentials, &port);
  builder.SetMaxReceiveMessageSize(max_message_bytes);
  builder.RegisterService(&jobs_service);
  builder.RegisterService(&templates_service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    spdlog::error("cannot listen on {}", listen);
    return 1;
  }
  // Health: "" is SERVING while the process runs (liveness); graindem.v1.Jobs only while
  // the job manager accepts jobs, after the templates were read (readiness).
  server->GetHealthCheckService()->SetServingStatus("graindem.v1.Jobs", false);
  manager.Start();
  bool ready = manager.stats().ready();
  server->GetHealthCheckService()->SetServingStatus("graindem.v1.Jobs", ready);
  server->GetHealthCheckService()->SetServingStatus("graindem.v1.Templates", true);
  graindem::server::http::OpsServer ops(manager, catalog, rejected);
  {
    // The metrics host itself, when it is a name or address to answer to.
    if (!metrics_host.empty() && metrics_host != "0.0.0.0" && metrics_host != "::") {
      allowed_hosts.push_back(metrics_host);
    }
    ops.SetAccess(&auth, allowed_hosts);
  }
  if (!metrics_listen.empty()) {
    graindem::StatusOr<int> bound = ops.Start(metrics_listen);
    if (!bound.ok()) {
      spdlog::error("{}", bound.status().message());
      return 2;
    }
    spdlog::info("metrics, job feed and dashboard on http://{} (port {})", metrics_listen,
                 bound.value());
    if (!metrics_port_file.empty()) {
      if (auto s = graindem::store::WriteFileAtomically(metrics_port_file,
                                                        std::to_string(bound.value()) + "\n");
          !s.ok()) {
        spdlog::error("{}", s.message());
        return 1;
      }
    }
  }
  spdlog::info("graindemd listening on {} (port {}), data in {}, {} workers x {} engine threads{}{}",
               listen, port, data_dir, jobs.workers, jobs.engine_threads,
               auth.enabled() ? ", token required" : "", tls_cert.empty() ? "" : ", TLS");
  if (!port_file.empty()) {
    if (auto s = graindem::store::WriteFileAtomically(port_file, std::to_string(port) + "\n");
        !s.ok()) {
      spdlog::error("{}", s.message());
      return 1;
    }
  }
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    // Readiness follows the store: NOT_SERVING while it cannot be written.
    if (const bool now = manager.stats().ready(); now != ready && !g_stop) {
      ready = now;
      server->GetHealthCheckService()->SetServingStatus("graindem.v1.Jobs", ready);
    }
  }
  spdlog::info("draining: running jobs checkpoint and resume after a restart");
  server->GetHealthCheckService()->Shutdown();  // every service NOT_SERVING from now on
  manager.Shutdown();
  ops.Stop();
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  spdlog::info("stopped");
  return 0;
}
