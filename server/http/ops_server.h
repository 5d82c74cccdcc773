// The operations HTTP endpoint of graindemd (off unless --metrics-listen is given), served with
// cpp-httplib on its own thread pool, read-only:
//   GET /metrics   Prometheus text exposition (server/http/metrics.h)
//   GET /v1/jobs   every job without its spec, newest first, as graindem.v1.ListJobsResponse in
//                  protobuf's JSON mapping (state, progress, times, result, error)
//   GET /          a static dashboard page that polls /v1/jobs and shows the job table with a
//                  live progress bar per job
//   GET /healthz   200 while the process runs (liveness); open
//   GET /readyz    200 while jobs are accepted and the store can be written, else 503; open
// Nothing here can change a job. With a token (--token-file) every other path needs
// `Authorization: Bearer <token>` (or `?token=` for the dashboard in a browser), else 401;
// without one, every other path checks the Host header against loopback names, the listen
// host and --allowed-host, else 403 (DNS rebinding). Bind it to loopback unless it has a token
// (docs/operations.md).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/status.h"
#include "graindem/v1/jobs.pb.h"
#include "server/auth.h"
#include "server/http/metrics.h"
#include "server/job_manager.h"
#include "server/jobs/template_catalog.h"

namespace httplib {
class Server;
}

namespace graindem::server::http {

class OpsServer {
 public:
  OpsServer(const JobManager& jobs, const jobs::TemplateCatalog& catalog,
            const RejectedRequests& rejected);
  ~OpsServer();
  OpsServer(const OpsServer&) = delete;
  OpsServer& operator=(const OpsServer&) = delete;

 // The token every path but the probes needs (not owned; outlives the server) and the host
  // names besides loopback that Host headers may carry. Before Start.
  void SetAccess(const BearerAuth* auth, std::vector<std::string> allowed_hosts);

  // Binds "host:port" (port 0 picks a free one; "[::1]:9464" for IPv6) and serves on a
  // thread. Returns the bound port.
  StatusOr<int> Start(const std::string& listen);
  void Stop();

  std::string MetricsText() const;
  std::string JobsJson() const;

 private:
  std::vector<v1::Job> AllJobs() const;
  // Member spheres of a job's scene (0 when the kind has no scene), cached by job name.
  std::int64_t SpheresOf(const std::string& name) const;

  const JobManager& jobs_;
  const jobs::TemplateCatalog& catalog_;
  const RejectedRequests& rejected_;
  const BearerAuth* auth_ = nullptr;
  std::vector<std::string> allowed_hosts_;
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
  mutable std::mutex cache_mu_;
  mutable std::map<std::string, std::int64_t> spheres_;
};

// "host:port" → host and port; false when malformed (port outside [0, 65535]).
bool SplitHostPort(const std::string& listen, std::string* host, int* port);

// The dashboard page (HTML with inline script, no external resources).
const char* DashboardHtml();

}  // namespace graindem::server::http
