// Prometheus text exposition (format 0.0.4) of the server's state, and the gRPC interceptor
// that counts refused requests. Everything is computed from the job table at scrape time
// (jobs by state, queue length, durations of finished jobs, throughput of running jobs), so
// the values after a restart are those of the durable store, and nothing is added to the
// engine's hot path.
#pragma once

#include <grpcpp/support/server_interceptor.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "graindem/v1/jobs.pb.h"
#include "server/job_manager.h"

namespace graindem::server::http {

// Counts every RPC that ends with a status other than OK, by method and status code.
class RejectedRequests {
 public:
  using Key = std::pair<std::string, grpc::StatusCode>;  // full method name, code
  void Count(const std::string& method, grpc::StatusCode code);
  std::map<Key, std::uint64_t> Snapshot() const;
  // For grpc::ServerBuilder::experimental().SetInterceptorCreators; `this` must outlive the
  // server.
  std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> InterceptorFactory();

 private:
  mutable std::mutex mu_;
  std::map<Key, std::uint64_t> counts_;
};

// Upper bounds of the job duration histogram [s]: 1 s to 1 day.
inline constexpr double kDurationBucketsS[] = {1, 10, 60, 300, 1800, 3600, 4 * 3600, 24 * 3600};

struct MetricsInput {
  JobManager::Stats stats;
  std::vector<v1::Job> jobs;                      // every job, without specs
  std::map<std::string, std::int64_t> spheres;    // job name → member spheres (running jobs)
  int templates = 0;
  int workers = 0;
  int engine_threads = 0;
  bool ready = false;
  std::map<RejectedRequests::Key, std::uint64_t> rejected;
};

std::string RenderMetrics(const MetricsInput& in);

// Upper-case gRPC status code name ("INVALID_ARGUMENT").
std::string StatusCodeName(grpc::StatusCode code);

}  // namespace graindem::server::http
