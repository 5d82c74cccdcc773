// The operations HTTP endpoint of graindemd (off unless --metrics-listen is given), served with
// cpp-httplib on its own thread pool, read-only:
//   GET /metrics   Prometheus text exposition (server/http/metrics.h)
//   GET /v1/jobs   every job without its spec, newest first, as graindem.v1.ListJobsResponse in
//                  protobuf's JSON mapping (state, progress, times, result, error)
//   GET /          a static dashboard page that polls /v1/jobs and shows the job table with a
//                  live progress bar per job
// Nothing here can change a job; there is no authentication, so bind it to loopback or a
// private network (docs/operations.md).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/status.h"
#include "graindem/v1/jobs.pb.h"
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
