#include "server/http/metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/core/number_text.h"

namespace graindem::server::http {

namespace {

class CountingInterceptor final : public grpc::experimental::Interceptor {
 public:
  CountingInterceptor(RejectedRequests* counts, std::string method)
      : counts_(counts), method_(std::move(method)) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::Status s = methods->GetSendStatus();
      if (!s.ok()) counts_->Count(method_, s.error_code());
    }
    methods->Proceed();
  }

 private:
  RejectedRequests* counts_;
  std::string method_;
};

class CountingFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit CountingFactory(RejectedRequests* counts) : counts_(counts) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    return new CountingInterceptor(counts_, info->method() != nullptr ? info->method() : "");
  }

 private:
  RejectedRequests* counts_;
};

// Label values: backslash, double quote and newline escaped.
std::string Label(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

// Prometheus' spelling of a sample value: every digit, infinities as +Inf / -Inf.
std::string SampleText(double v) {
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  return ExactNumberText(v);
}

std::string LowerStateName(v1::JobState s) {
  std::string n = v1::JobState_Name(s);
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  return n;
}

void Header(std::ostringstream& o, const char* name, const char* type, const char* help) {
  o << "# HELP " << name << ' ' << help << "\n# TYPE " << name << ' ' << type << '\n';
}

}  // namespace

void RejectedRequests::Count(const std::string& method, grpc::StatusCode code) {
  std::lock_guard lock(mu_);
  ++counts_[{method, code}];
}

std::map<RejectedRequests::Key, std::uint64_t> RejectedRequests::Snapshot() const {
  std::lock_guard lock(mu_);
  return counts_;
}

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>
RejectedRequests::InterceptorFactory() {
  return std::make_unique<CountingFactory>(this);
}

std::string StatusCodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK: return "OK";
    case grpc::StatusCode::CANCELLED: return "CANCELLED";
    case grpc::StatusCode::UNKNOWN: return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED: return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND: return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS: return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED: return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED: return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE: return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED: return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL: return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE: return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS: return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED: return "UNAUTHENTICATED";
    default: return "CODE_" + std::to_string(static_cast<int>(code));
  }
}

std::string RenderMetrics(const MetricsInput& in) {
  std::ostringstream o;
  Header(o, "graindem_ready", "gauge",
         "1 when the server accepts jobs (workers started, not draining, store writable), else 0");
  o << "graindem_ready " << (in.ready ? 1 : 0) << '\n';
  Header(o, "graindem_store_writable", "gauge",
         "1 when the last probe of the job store (a 4 KiB durable write) succeeded, else 0");
  o << "graindem_store_writable " << (in.stats.store_writable ? 1 : 0) << '\n';
  Header(o, "graindem_quarantined_total", "counter",
         "set aside at this start: job folders that could not be read back (what=\"record\") "
         "and jobs failed after --max-attempts crashed runs (what=\"job\")");
  o << "graindem_quarantined_total{what=\"record\"} " << in.stats.quarantined_records << '\n';
  o << "graindem_quarantined_total{what=\"job\"} " << in.stats.quarantined_jobs << '\n';
  Header(o, "graindem_workers", "gauge", "jobs run at the same time (--workers)");
  o << "graindem_workers " << in.workers << '\n';
  Header(o, "graindem_engine_threads", "gauge", "engine threads per job (--engine-threads)");
  o << "graindem_engine_threads " << in.engine_threads << '\n';
  Header(o, "graindem_templates", "gauge", "shape templates in the catalog");
  o << "graindem_templates " << in.templates << '\n';

  Header(o, "graindem_jobs", "gauge", "jobs in the job table by state");
  for (v1::JobState s : {v1::QUEUED, v1::RUNNING, v1::SUCCEEDED, v1::FAILED, v1::CANCELLED}) {
    auto it = in.stats.jobs_by_state.find(s);
    o << "graindem_jobs{state=\"" << LowerStateName(s) << "\"} "
      << (it == in.stats.jobs_by_state.end() ? 0 : it->second) << '\n';
  }
  Header(o, "graindem_queue_length", "gauge", "jobs waiting for a worker");
  o << "graindem_queue_length " << in.stats.queue_length << '\n';
  Header(o, "graindem_watch_subscribers", "gauge", "open WatchJob streams (snapshot subscribers)");
  o << "graindem_watch_subscribers " << in.stats.watchers << '\n';

  // Finished jobs: wall-clock time from the first start to the end, over all attempts.
  const size_t nb = std::size(kDurationBucketsS);
  std::vector<std::uint64_t> buckets(nb, 0);
  std::uint64_t count = 0;
  double sum = 0.0;
  for (const v1::Job& j : in.jobs) {
    if (!IsTerminal(j.state()) || j.start_time_unix_ms() <= 0 || j.end_time_unix_ms() <= 0) continue;
    const double d =
        static_cast<double>(j.end_time_unix_ms() - j.start_time_unix_ms()) / 1000.0;
    ++count;
    sum += d;
    for (size_t b = 0; b < nb; ++b) {
      if (d <= kDurationBucketsS[b]) ++buckets[b];
    }
  }
  Header(o, "graindem_job_duration_seconds", "histogram",
         "wall-clock time of finished jobs from start to end [s] (jobs that ran)");
  for (size_t b = 0; b < nb; ++b) {
    o << "graindem_job_duration_seconds_bucket{le=\"" << SampleText(kDurationBucketsS[b]) << "\"} "
      << buckets[b] << '\n';
  }
  o << "graindem_job_duration_seconds_bucket{le=\"+Inf\"} " << count << '\n';
  o << "graindem_job_duration_seconds_sum " << SampleText(sum) << '\n';
  o << "graindem_job_duration_seconds_count " << count << '\n';

  Header(o, "graindem_job_steps_per_second", "gauge",
         "engine time steps per wall-clock second of each running job [1/s]");
  double sphere_steps = 0.0;
  for (const v1::Job& j : in.jobs) {
    if (j.state() != v1::RUNNING) continue;
    const double sps = j.progress().steps_per_second();
    o << "graindem_job_steps_per_second{job=\"" << Label(j.name()) << "\"} " << SampleText(sps) << '\n';
    auto it = in.spheres.find(j.name());
    if (it != in.spheres.end()) sphere_steps += sps * static_cast<double>(it->second);
  }
  Header(o, "graindem_engine_sphere_steps_per_second", "gauge",
         "member spheres x time steps per wall-clock second, summed over running jobs [1/s]");
  o << "graindem_engine_sphere_steps_per_second " << SampleText(sphere_steps) << '\n';
  Header(o, "graindem_job_progress_ratio", "gauge", "fraction of the steps done of each running job");
  for (const v1::Job& j : in.jobs) {
    if (j.state() != v1::RUNNING) continue;
    o << "graindem_job_progress_ratio{job=\"" << Label(j.name()) << "\"} "
      << SampleText(j.progress().fraction()) << '\n';
  }

  Header(o, "graindem_rejected_requests_total", "counter",
         "gRPC calls that ended with a status other than OK, by method and code");
  for (const auto& [key, n] : in.rejected) {
    o << "graindem_rejected_requests_total{method=\"" << Label(key.first) << "\",code=\""
      << StatusCodeName(key.second) << "\"} " << n << '\n';
  }
  return o.str();
}

}  // namespace graindem::server::http
