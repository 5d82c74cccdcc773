#include "server/http/ops_server.h"

#include <google/protobuf/util/json_util.h>
#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <charconv>

#include "server/jobs/scene_from_proto.h"

namespace graindem::server::http {

bool SplitHostPort(const std::string& listen, std::string* host, int* port) {
  const size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= listen.size()) return false;
  std::string h = listen.substr(0, colon);
  if (h.size() >= 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  const std::string p = listen.substr(colon + 1);
  int value = -1;
  const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), value);
  if (ec != std::errc() || end != p.data() + p.size() || value < 0 || value > 65535) return false;
  if (h.empty()) return false;
  *host = h;
  *port = value;
  return true;
}

OpsServer::OpsServer(const JobManager& jobs, const jobs::TemplateCatalog& catalog,
                     const RejectedRequests& rejected)
    : jobs_(jobs), catalog_(catalog), rejected_(rejected) {}

OpsServer::~OpsServer() { Stop(); }

void OpsServer::SetAccess(const BearerAuth* auth, std::vector<std::string> allowed_hosts) {
  auth_ = auth;
  allowed_hosts_ = std::move(allowed_hosts);
  for (std::string& h : allowed_hosts_) {
    for (char& c : h) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
}

namespace {

// The host of a Host header value, lower case, without the port ("[::1]:9464" → "[::1]").
std::string HostOf(const std::string& value) {
  std::string h = value;
  if (!h.empty() && h.front() == '[') {
    const size_t close = h.find(']');
    h = close == std::string::npos ? h : h.substr(0, close + 1);
  } else if (const size_t colon = h.find(':'); colon != std::string::npos) {
    h = h.substr(0, colon);
  }
  for (char& c : h) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return h;
}

}  // namespace

std::vector<v1::Job> OpsServer::AllJobs() const {
  std::vector<v1::Job> all;
  v1::ListJobsRequest request;
  request.set_page_size(1000);
  for (;;) {
    v1::ListJobsResponse page;
    if (!jobs_.List(request, &page).ok()) break;
    for (v1::Job& j : *page.mutable_jobs()) all.push_back(std::move(j));
    if (page.next_page_token().empty()) break;
    request.set_page_token(page.next_page_token());
  }
  return all;
}

std::int64_t OpsServer::SpheresOf(const std::string& name) const {
  {
    std::lock_guard lock(cache_mu_);
    auto it = spheres_.find(name);
    if (it != spheres_.end()) return it->second;
  }
  v1::Job job;
  if (!jobs_.Get(name, &job).ok()) return 0;
  v1::Scene scene;
  if (job.spec().has_scene()) {
    scene = job.spec().scene();
  } else if (job.spec().kind_case() == v1::JobSpec::kSceneJson) {
    StatusOr<v1::Scene> parsed = jobs::ParseSceneJson(job.spec().scene_json());
    if (parsed.ok()) scene = std::move(parsed.value());
  }
  std::map<std::string, std::int64_t> members;
  for (const v1::ClumpType& t : scene.clump_types()) members[t.name()] = t.members_size();
  std::int64_t n = scene.bodies_size();
  for (const v1::Clump& c : scene.clumps()) n += members[c.type()];
  std::lock_guard lock(cache_mu_);
  spheres_[name] = n;
  return n;
}

std::string OpsServer::MetricsText() const {
  MetricsInput in;
  in.stats = jobs_.stats();
  in.jobs = AllJobs();
  for (const v1::Job& j : in.jobs) {
    if (j.state() == v1::RUNNING) in.spheres[j.name()] = SpheresOf(j.name());
  }
  in.templates = catalog_.size();
  in.workers = jobs_.options().workers;
  in.engine_threads = jobs_.options().engine_threads;
  in.ready = in.stats.ready();
  in.rejected = rejected_.Snapshot();
  return RenderMetrics(in);
}

std::string OpsServer::JobsJson() const {
  v1::ListJobsResponse all;
  for (v1::Job& j : AllJobs()) *all.add_jobs() = std::move(j);
  all.set_total_size(all.jobs_size());
  google::protobuf::util::JsonPrintOptions print;
  print.always_print_primitive_fields = true;
  std::string json;
  if (!google::protobuf::util::MessageToJsonString(all, &json, print).ok()) return "{}";
  return json;
}

StatusOr<int> OpsServer::Start(const std::string& listen) {
  std::string host;
  int port = 0;
  if (!SplitHostPort(listen, &host, &port)) {
    return InvalidArgument("--metrics-listen: '" + listen +
                           "' is not host:port with a port in [0, 65535]");
  }
  http_ = std::make_unique<httplib::Server>();
  http_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    using R = httplib::Server::HandlerResponse;
    if (req.path == "/healthz" || req.path == "/readyz") return R::Unhandled;  // probes: open
    if (auth_ == nullptr || !auth_->enabled()) {
      // No token: only pages of this machine's own names may ask (a web page elsewhere could
      // otherwise reach a loopback port through DNS rebinding). With a token, the token decides
      // (Prometheus scrapes by pod IP).
      const std::string asked = HostOf(req.get_header_value("Host"));
      if (!IsLoopbackHost(asked) &&
          std::find(allowed_hosts_.begin(), allowed_hosts_.end(), asked) == allowed_hosts_.end()) {
        res.status = 403;
        res.set_content("Host '" + asked + "' is not served here: loopback names and "
                        "--allowed-host values only (or configure --token-file)\n", "text/plain");
        return R::Handled;
      }
    } else {
      const std::string header = req.get_header_value("Authorization");
      const std::string query = req.has_param("token") ? "Bearer " + req.get_param_value("token") : "";
      if (!auth_->Accepts(header.empty() ? query : header)) {
        res.status = 401;
        res.set_header("WWW-Authenticate", "Bearer");
        res.set_content("authorization: this endpoint needs 'Authorization: Bearer <token>' (or "
                        "?token=<token>)\n", "text/plain");
        return R::Handled;
      }
    }
    return R::Unhandled;
  });
  http_->Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(MetricsText(), "text/plain; version=0.0.4; charset=utf-8");
  });
  http_->Get("/v1/jobs", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(JobsJson(), "application/json");
  });
  // Probes for load balancers and Kubernetes: open, and they say nothing about the jobs.
  http_->Get("/healthz", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("ok\n", "text/plain");
  });
  http_->Get("/readyz", [this](const httplib::Request&, httplib::Response& res) {
    const JobManager::Stats st = jobs_.stats();
    if (st.ready()) {
      res.set_content("ready\n", "text/plain");
      return;
    }
    res.status = 503;
    res.set_content(!st.accepting ? "not ready: not accepting jobs (starting or draining)\n"
                                  : "not ready: the job store cannot be written\n",
                    "text/plain");
  });
  http_->Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(DashboardHtml(), "text/html; charset=utf-8");
  });
  const int bound = port == 0 ? http_->bind_to_any_port(host) : (http_->bind_to_port(host, port) ? port : -1);
  if (bound <= 0) {
    http_.reset();
    return Status(StatusCode::kUnavailable, "--metrics-listen: cannot bind " + listen);
  }
  thread_ = std::thread([this] { http_->listen_after_bind(); });
  return bound;
}

void OpsServer::Stop() {
  if (http_) http_->stop();
  if (thread_.joinable()) thread_.join();
  http_.reset();
}

}  // namespace graindem::server::http
