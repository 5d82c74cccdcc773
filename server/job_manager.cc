#include "server/job_manager.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

#include "engine/io/durable_file.h"
#include "engine/io/template_library.h"
#include "server/jobs/progress_to_proto.h"
#include "server/jobs/result_to_proto.h"
#include "server/jobs/snapshot_to_proto.h"
#include "server/page_token.h"
#include "server/service_status.h"
#include "server/sha256.h"
#include "server/store/atomic_file.h"

namespace graindem::server {

namespace {

std::int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

const char* StateName(v1::JobState s) { return v1::JobState_Name(s).c_str(); }

// Newest first; ties (same millisecond) by id, so the order is total and pages are stable.
bool NewerFirst(const v1::Job& a, const v1::Job& b) {
  if (a.create_time_unix_ms() != b.create_time_unix_ms()) {
    return a.create_time_unix_ms() > b.create_time_unix_ms();
  }
  return a.name() > b.name();
}

}  // namespace

bool IsTerminal(v1::JobState state) {
  return state == v1::SUCCEEDED || state == v1::FAILED || state == v1::CANCELLED;
}

v1::Job WithoutSpec(const v1::Job& job) {
  v1::Job copy = job;
  copy.clear_spec();
  return copy;
}

JobManager::JobManager(store::JobStore store, JobManagerOptions options,
                       std::vector<std::string>* log)
    : store_(std::move(store)), options_(std::move(options)) {
  std::vector<std::string> problems;
  std::vector<v1::Job> stored = store_.LoadAll(&problems);
  for (const std::string& p : problems) {
    spdlog::error("job store: {}", p);
    if (p.rfind("error: jobs/", 0) == 0) ++quarantined_records_;
  }
  if (log != nullptr) log->insert(log->end(), problems.begin(), problems.end());
  std::sort(stored.begin(), stored.end(), [](const v1::Job& a, const v1::Job& b) {
    return NewerFirst(b, a);  // oldest first: the queue order
  });
  for (v1::Job& job : stored) {
    const std::string id = job.name().substr(5);
    if (!job.request_id().empty()) by_request_id_[job.request_id()] = id;
    if (job.state() == v1::RUNNING && job.attempts_since_drain() >= options_.max_attempts) {
      // Every attempt since the last drain ended with the server gone (a crash, not a drain: a
      // drained job is RUNNING with stage "interrupted" and attempts_since_drain 0): running it
      // again would take the server down again. Drains in between do not count: a job resumed
      // across many planned restarts is not a job that crashes the server.
      if (job.progress().stage() != "interrupted") {
        job.set_state(v1::FAILED);
        job.set_end_time_unix_ms(NowUnixMs());
        job.mutable_progress()->set_stage("failed");
        *job.mutable_error() = ToErrorStatus(
            {grpc::StatusCode::INTERNAL,
             "quarantined: the server stopped unexpectedly during each of its " +
                 std::to_string(job.attempts_since_drain()) + " attempts (--max-attempts " +
                 std::to_string(options_.max_attempts) + "); it is not run again"});
        if (Status s = store_.Save(job); !s.ok()) {
          spdlog::error("{}: cannot record the quarantine: {}", job.name(), s.message());
        }
        spdlog::error("{}: quarantined after {} attempts that each ended with the server down",
                      job.name(), job.attempts_since_drain());
        ++quarantined_jobs_;
        if (log != nullptr) log->push_back(job.name() + ": quarantined (FAILED)");
      }
    }
    if (job.state() == v1::QUEUED || job.state() == v1::RUNNING) {
      const bool was_running = job.state() == v1::RUNNING;
      job.set_state(v1::QUEUED);
      job.mutable_progress()->set_stage(was_running ? "resuming" : "queued");
      queue_.push_back(id);
      if (log != nullptr) {
        log->push_back(job.name() + (was_running ? ": was running; resumes from step " +
                                                       std::to_string(job.checkpoint_step())
                                                 : ": queued"));
      }
    }
    auto entry = std::make_unique<Entry>();
    entry->job = std::move(job);
    jobs_.emplace(id, std::move(entry));
  }
}

JobManager::~JobManager() { Shutdown(); }

void JobManager::Start() {
  const Status probe = store_.ProbeWritable();  // ready from the start only if it can be written
  std::lock_guard lock(mu_);
  if (!workers_.empty() || stopping_) return;
  store_writable_ = probe.ok();
  store_problem_ = probe.ok() ? "" : probe.message();
  if (!probe.ok()) spdlog::error("job store: cannot be written ({}); not ready until it can", probe.message());
  for (int k = 0; k < std::max(1, options_.workers); ++k) {
    workers_.emplace_back([this] { WorkerLoop(); });
  }
  prober_ = std::thread([this] { ProbeLoop(); });
}

void JobManager::ProbeStoreSoon() {
  {
    std::lock_guard lock(mu_);
    probe_now_ = true;
  }
  probe_cv_.notify_all();
}

void JobManager::ProbeLoop() {
  const auto interval = std::chrono::duration<double>(std::max(0.01, options_.store_probe_interval_s));
  std::unique_lock lock(mu_);
  while (!stopping_) {
    probe_now_ = false;
    lock.unlock();
    const Status s = store_.ProbeWritable();
    lock.lock();
    if (s.ok() != store_writable_) {
      if (s.ok()) {
        spdlog::info("job store: writable again; ready");
      } else {
        spdlog::error("job store: cannot be written ({}); not ready until it can", s.message());
      }
    }
    store_writable_ = s.ok();
    store_problem_ = s.ok() ? "" : s.message();
    probe_cv_.wait_for(lock, interval, [this] { return stopping_ || probe_now_; });
  }
}

void JobManager::Shutdown() {
  {
    std::lock_guard lock(mu_);
    accepting_ = false;
    stopping_ = true;
  }
  interrupt_ = true;
  cv_.notify_all();
  probe_cv_.notify_all();
  for (std::thread& t : workers_) {
    if (t.joinable()) t.join();
  }
  workers_.clear();
  if (prober_.joinable()) prober_.join();
}

JobManager::Stats JobManager::stats() const {
  std::lock_guard lock(mu_);
  Stats s;
  for (const auto& [id, e] : jobs_) {
    ++s.jobs_by_state[e->job.state()];
    s.watchers += static_cast<int>(e->watchers.size());
  }
  s.queue_length = static_cast<int>(queue_.size());
  s.accepting = accepting_ && !stopping_ && !workers_.empty();
  s.store_writable = store_writable_;
  s.store_problem = store_problem_;
  s.quarantined_records = quarantined_records_;
  s.quarantined_jobs = quarantined_jobs_;
  return s;
}

std::string JobManager::NewJobId() {
  // Random ids: no two servers sharing storage, and no restart, can hand out the same one.
  static thread_local std::mt19937_64 rng(std::random_device{}());
  for (;;) {
    char id[32];
    std::snprintf(id, sizeof(id), "job-%012llx",
                  static_cast<unsigned long long>(rng() & 0xffffffffffffULL));
    if (jobs_.count(id) == 0) return id;
  }
}

Status JobManager::SaveEntry(Entry& entry) {
  std::lock_guard save_lock(entry.save_mutex);
  v1::Job copy;
  {
    std::lock_guard lock(mu_);
    copy = entry.job;
  }
  Status s = store_.Save(copy);
  if (!s.ok()) ProbeStoreSoon();  // readiness follows a failed save at once
  return s;
}

Status JobManager::SaveOutcome(Entry& entry, const v1::Job& job) {
  Status s;
  {
    std::lock_guard save_lock(entry.save_mutex);
    s = store_.Save(job);
    if (!s.ok()) ProbeStoreSoon();
  }
  std::lock_guard lock(mu_);
  entry.job = job;
  return s;
}

JobManager::Entry* JobManager::Find(const std::string& name, grpc::Status* status) const {
  std::string id;
  *status = ParseJobName(name, "name", &id);
  if (!status->ok()) return nullptr;
  auto it = jobs_.find(id);
  if (it == jobs_.end()) {
    *status = NotFoundError("name: no job '" + name + "'");
    return nullptr;
  }
  return it->second.get();
}

grpc::Status JobManager::Submit(const v1::SubmitJobRequest& request, v1::Job* out) {
  // The retry of a request that was already accepted answers with its job, before validation:
  // what the job did since (a template it made, a limit changed at a restart) must not turn
  // the retry into a refusal.
  if (!request.request_id().empty()) {
    std::lock_guard lock(mu_);
    auto known = by_request_id_.find(request.request_id());
    if (known != by_request_id_.end() &&
        jobs_.at(known->second)->job.spec().SerializeAsString() == request.spec().SerializeAsString()) {
      *out = jobs_.at(known->second)->job;
      return grpc::Status::OK;
    }
  }
  ValidatedJob validated;
  if (grpc::Status s = ValidateSubmit(request, options_.limits, options_.catalog, &validated);
      !s.ok()) {
    return s;
  }
  Entry* entry = nullptr;
  {
    std::lock_guard lock(mu_);
    if (!accepting_) return UnavailableError("the server is shutting down; retry later");
    if (!validated.job.specimen_job_id.empty()) {
      auto it = jobs_.find(validated.job.specimen_job_id);
      const std::string& ref = request.spec().shear_test().specimen_job();
      if (it == jobs_.end()) {
        return NotFoundError("spec.shear_test.specimen_job: no job '" + ref + "'");
      }
      const v1::Job& sj = it->second->job;
      if (sj.kind() != v1::JOB_KIND_SPECIMEN || sj.state() != v1::SUCCEEDED) {
        return FailedPreconditionError(
            "spec.shear_test.specimen_job: " + ref + " is a " +
            (sj.kind() == v1::JOB_KIND_SPECIMEN ? std::string("specimen") : std::string("non-specimen")) +
            " job in state " + StateName(sj.state()) +
            "; a shear test needs a SUCCEEDED specimen job");
      }
    }
    // Checked again under the lock that DeleteTemplate holds: a template this job names cannot
    // disappear between the validation and the job's creation.
    for (const std::string& t : jobs::TemplatesNamedBy(request.spec())) {
      if (options_.catalog != nullptr && !options_.catalog->Find(t)) {
        return NotFoundError("spec: template '" + t + "' was deleted meanwhile");
      }
    }
    if (validated.job.kind == v1::JOB_KIND_TEMPLATE) {
      for (const auto& [other_id, other] : jobs_) {
        if (other->job.kind() != v1::JOB_KIND_TEMPLATE || IsTerminal(other->job.state())) continue;
        if (other->job.spec().template_build().template_id() ==
            request.spec().template_build().template_id()) {
          return {grpc::StatusCode::ALREADY_EXISTS,
                  "spec.template_build.template_id: jobs/" + other_id + " is already making '" +
                      request.spec().template_build().template_id() + "'"};
        }
      }
    }
    if (!request.request_id().empty()) {
      auto known = by_request_id_.find(request.request_id());
      if (known != by_request_id_.end()) {
        const v1::Job& job = jobs_.at(known->second)->job;
        if (job.spec().SerializeAsString() != request.spec().SerializeAsString()) {
          return InvalidArgumentError("request_id: '" + request.request_id() +
                                      "' was already used for " + job.name() +
                                      " with a different spec");
        }
        *out = job;  // the retry of a request that already succeeded
        return grpc::Status::OK;
      }
    }
    std::string id;
    if (!request.job_id().empty()) {
      id = request.job_id().substr(5);
      if (jobs_.count(id) != 0) {
        return {grpc::StatusCode::ALREADY_EXISTS, "job_id: " + request.job_id() + " exists"};
      }
      // A folder the store could not read back nor set aside: never reuse its id (its old
      // checkpoint would be resumed as the new job's).
      if (store_.HasFolder(id)) {
        return {grpc::StatusCode::ALREADY_EXISTS,
                "job_id: " + request.job_id() +
                    " names a stored job folder that could not be read (see the server log)"};
      }
    } else {
      do {
        id = NewJobId();
      } while (jobs_.count(id) != 0 || store_.HasFolder(id));
    }
    const auto queued = static_cast<int>(queue_.size());
    if (queued >= options_.queue_limit) {
      return ResourceExhaustedError("queue: " + std::to_string(queued) +
                                    " jobs are waiting, the limit of this server; retry later");
    }
    auto e = std::make_unique<Entry>();
    v1::Job& job = e->job;
    job.set_name("jobs/" + id);
    job.set_display_name(request.spec().display_name());
    job.set_kind(validated.job.kind);
    job.set_state(v1::QUEUED);
    *job.mutable_spec() = request.spec();
    job.set_request_id(request.request_id());
    job.set_create_time_unix_ms(NowUnixMs());
    job.set_engine_threads(options_.engine_threads);
    job.mutable_progress()->set_stage("queued");
    job.mutable_progress()->set_total_steps(validated.steps);
    job.mutable_progress()->set_duration_s(validated.job.scene.duration);
    entry = e.get();
    jobs_.emplace(id, std::move(e));
    if (!request.request_id().empty()) by_request_id_[request.request_id()] = id;
  }
  // Acknowledged only once it is on disk: an accepted job is never lost.
  if (Status s = SaveEntry(*entry); !s.ok()) {
    std::lock_guard lock(mu_);
    by_request_id_.erase(request.request_id());
    jobs_.erase(entry->job.name().substr(5));
    return ToGrpcStatus(s);
  }
  {
    std::lock_guard lock(mu_);
    queue_.push_back(entry->job.name().substr(5));
    *out = entry->job;
  }
  cv_.notify_one();
  spdlog::info("{}: queued ({} steps)", out->name(), out->progress().total_steps());
  return grpc::Status::OK;
}

grpc::Status JobManager::Get(const std::string& name, v1::Job* out) const {
  std::lock_guard lock(mu_);
  grpc::Status s;
  const Entry* e = Find(name, &s);
  if (e != nullptr) *out = e->job;
  return s;
}

grpc::Status JobManager::List(const v1::ListJobsRequest& request,
                              v1::ListJobsResponse* out) const {
  if (request.page_size() < 0) return InvalidArgumentError("page_size: must be >= 0");
  const int page_size = request.page_size() == 0 ? 50 : std::min(request.page_size(), 1000);
  PagePosition after;
  if (!request.page_token().empty() && !DecodePageToken(request.page_token(), &after)) {
    return InvalidArgumentError("page_token: not a token returned by ListJobs");
  }
  auto wanted = [&](const v1::Job& j) {
    const auto& st = request.states();
    const auto& kd = request.kinds();
    return (st.empty() || std::find(st.begin(), st.end(), j.state()) != st.end()) &&
           (kd.empty() || std::find(kd.begin(), kd.end(), j.kind()) != kd.end());
  };
  std::vector<const v1::Job*> matching;
  {
    std::lock_guard lock(mu_);
    for (const auto& [id, e] : jobs_) {
      if (wanted(e->job)) matching.push_back(&e->job);
    }
    std::sort(matching.begin(), matching.end(),
              [](const v1::Job* a, const v1::Job* b) { return NewerFirst(*a, *b); });
    out->set_total_size(static_cast<int>(matching.size()));
    auto it = matching.begin();
    if (!request.page_token().empty()) {
      v1::Job marker;
      marker.set_create_time_unix_ms(after.create_time_unix_ms);
      marker.set_name(after.name);
      it = std::upper_bound(matching.begin(), matching.end(), &marker,
                            [](const v1::Job* a, const v1::Job* b) { return NewerFirst(*a, *b); });
    }
    for (; it != matching.end() && out->jobs_size() < page_size; ++it) {
      *out->add_jobs() = request.include_spec() ? **it : WithoutSpec(**it);
    }
    if (it != matching.end() && out->jobs_size() > 0) {
      const v1::Job& last = out->jobs(out->jobs_size() - 1);
      out->set_next_page_token(EncodePageToken({last.create_time_unix_ms(), last.name()}));
    }
  }
  return grpc::Status::OK;
}

grpc::Status JobManager::Cancel(const std::string& name, v1::Job* out) {
  Entry* e = nullptr;
  bool save = false;
  v1::Job cancelled;  // a QUEUED job's outcome, shown once it is stored
  {
    std::lock_guard lock(mu_);
    grpc::Status s;
    e = Find(name, &s);
    if (e == nullptr) return s;
    const v1::Job& job = e->job;
    if (IsTerminal(job.state())) {
      return FailedPreconditionError("name: " + name + " is already " + StateName(job.state()) +
                                     "; only QUEUED or RUNNING jobs can be cancelled");
    }
    e->cancel = true;
    *out = job;  // a RUNNING job turns CANCELLED within milliseconds (AIP-151: asynchronous)
    if (job.state() == v1::QUEUED) {
      // Out of the queue now (no worker takes it); CANCELLED for everyone once it is stored.
      std::erase(queue_, job.name().substr(5));
      cancelled = job;
      cancelled.set_state(v1::CANCELLED);
      cancelled.set_end_time_unix_ms(NowUnixMs());
      cancelled.mutable_progress()->set_stage("cancelled");
      *cancelled.mutable_error() =
          ToErrorStatus({grpc::StatusCode::CANCELLED, "cancelled while queued"});
      save = true;
    }
  }
  if (save) {
    Status s;
    {
      std::lock_guard save_lock(e->save_mutex);
      s = store_.Save(cancelled);
      if (!s.ok()) ProbeStoreSoon();
    }
    if (!s.ok()) {
      // The store still says QUEUED, and so does memory (or a restart would run a job this
      // call reported cancelled). It keeps its turn at the head of the queue.
      {
        std::lock_guard lock(mu_);
        e->cancel = false;
        queue_.push_front(cancelled.name().substr(5));
      }
      cv_.notify_one();
      return ToGrpcStatus(s);
    }
    {
      std::lock_guard lock(mu_);
      e->job = cancelled;
    }
    *out = cancelled;
    PublishTerminal(*e);
  }
  return grpc::Status::OK;
}

grpc::Status JobManager::Result(const std::string& name, std::string* path,
                                v1::ResultInfo* info) const {
  std::lock_guard lock(mu_);
  grpc::Status s;
  const Entry* e = Find(name, &s);
  if (e == nullptr) return s;
  if (e->job.state() != v1::SUCCEEDED) {
    return FailedPreconditionError("name: " + name + " is " + StateName(e->job.state()) +
                                   "; results exist only for SUCCEEDED jobs");
  }
  *path = store_.ResultPath(e->job.name().substr(5));
  *info = e->job.result();
  return grpc::Status::OK;
}

grpc::Status JobManager::Watch(const std::string& name, std::shared_ptr<WatchSink> sink,
                               v1::Job* now) {
  std::lock_guard lock(mu_);
  grpc::Status s;
  Entry* e = Find(name, &s);
  if (e == nullptr) return s;
  *now = WithoutSpec(e->job);
  if (!IsTerminal(e->job.state())) e->watchers.push_back(std::move(sink));
  return grpc::Status::OK;
}

void JobManager::Unwatch(const std::string& name, const WatchSink* sink) {
  std::lock_guard lock(mu_);
  grpc::Status s;
  Entry* e = Find(name, &s);
  if (e == nullptr) return;
  std::erase_if(e->watchers, [sink](const auto& w) { return w.get() == sink; });
}

void JobManager::PublishTerminal(Entry& entry) {
  std::vector<std::shared_ptr<WatchSink>> watchers;
  v1::JobUpdate update;
  {
    std::lock_guard lock(mu_);
    watchers.swap(entry.watchers);
    *update.mutable_job() = WithoutSpec(entry.job);
  }
  for (const auto& w : watchers) w->Publish(update);
}

void JobManager::OnProgress(Entry& entry, const World* world,
                            const std::function<void(v1::Progress*)>& fill) {
  std::vector<std::shared_ptr<WatchSink>> watchers;
  v1::JobUpdate update;
  {
    std::lock_guard lock(mu_);
    fill(entry.job.mutable_progress());
    if (entry.watchers.empty()) return;
    watchers = entry.watchers;
    *update.mutable_job() = WithoutSpec(entry.job);
  }
  if (world == nullptr) {
    for (const auto& w : watchers) w->Publish(update);
    return;
  }
  // Snapshots cost a pass over the contacts: only when a watcher asked and is due.
  std::unique_ptr<v1::ForceChainSnapshot> snapshot;
  for (const auto& w : watchers) {
    const double interval = w->force_chain_interval_s();
    if (interval > 0.0 && world->time() - w->last_force_chain_time_s >= interval) {
      if (!snapshot) {
        snapshot = std::make_unique<v1::ForceChainSnapshot>(
            jobs::ForceChainSnapshotOf(*world, options_.max_strong_contacts));
      }
      w->last_force_chain_time_s = world->time();
      v1::JobUpdate with = update;
      *with.mutable_force_chains() = *snapshot;
      with.mutable_job()->mutable_progress()->set_contact_count(snapshot->contact_count());
      w->Publish(with);
    } else {
      w->Publish(update);
    }
  }
}

void JobManager::WorkerLoop() {
  // Engine threads per job: OpenMP's thread count is per calling thread.
  if (options_.engine_threads > 0) omp_set_num_threads(options_.engine_threads);
  for (;;) {
    Entry* entry = nullptr;
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      const std::string id = queue_.front();
      queue_.pop_front();
      entry = jobs_.at(id).get();
      v1::Job& job = entry->job;
      if (job.state() != v1::QUEUED) continue;
      job.set_state(v1::RUNNING);
      if (job.start_time_unix_ms() == 0) job.set_start_time_unix_ms(NowUnixMs());
      job.set_attempts(job.attempts() + 1);
      job.set_attempts_since_drain(job.attempts_since_drain() + 1);
      job.mutable_progress()->set_stage("starting");
    }
    RunJob(*entry);
  }
}

void JobManager::RunJob(Entry& entry) {
  const std::string id = entry.job.name().substr(5);
  if (Status s = SaveEntry(entry); !s.ok()) spdlog::warn("{}: {}", entry.job.name(), s.message());
  jobs::EngineJob spec;
  grpc::Status status = ToGrpcStatus(jobs::EngineJobOfSpec(entry.job.spec(), options_.catalog, &spec));
  v1::ResultInfo info;
  if (status.ok()) {
    spdlog::info("{}: running (attempt {})", entry.job.name(), entry.job.attempts());
    // A job that throws fails alone, with the reason; the server keeps serving.
    try {
      StatusOr<v1::ResultInfo> r = spec.kind == v1::JOB_KIND_SCENE ? RunScene(entry, spec)
                                   : spec.kind == v1::JOB_KIND_TEMPLATE
                                       ? RunTemplate(entry, spec)
                                       : RunLab(entry, spec);
      status = ToGrpcStatus(r.status());
      if (r.ok()) info = std::move(r.value());
    } catch (const std::bad_alloc&) {
      status = {grpc::StatusCode::RESOURCE_EXHAUSTED,
                "the job needs more memory than this server has (std::bad_alloc)"};
    } catch (const std::exception& e) {
      status = {grpc::StatusCode::INTERNAL, std::string("the job stopped on an error: ") + e.what()};
    }
  }
  if (status.error_code() == grpc::StatusCode::INTERNAL &&
      store::DiskNearlyFull(store_.JobDir(id))) {
    // A writer that cannot tell (HDF5 reports no errno): the disk is what ran out.
    status = {grpc::StatusCode::RESOURCE_EXHAUSTED,
              status.error_message() + " (the disk holding the job store is full)"};
  }
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE && interrupt_) {
    // Drained: stays RUNNING on disk with its checkpoint, and resumes after the restart.
    {
      std::lock_guard lock(mu_);
      entry.job.mutable_progress()->set_stage("interrupted");
      entry.job.set_attempts_since_drain(0);
    }
    if (Status s = SaveEntry(entry); !s.ok()) spdlog::warn("{}: {}", entry.job.name(), s.message());
    spdlog::info("{}: interrupted by shutdown at checkpoint step {}", entry.job.name(),
                 entry.job.checkpoint_step());
    return;
  }
  // The outcome is stored before anyone can see it: a GetJob that answers SUCCEEDED, FAILED or
  // CANCELLED is answered from a durable record, so a crash right after it cannot bring the job
  // back as RUNNING (and run a cancelled job again).
  v1::Job job;
  {
    std::lock_guard lock(mu_);
    job = entry.job;
  }
  job.set_end_time_unix_ms(NowUnixMs());
  if (status.ok()) {
    job.set_state(v1::SUCCEEDED);
    *job.mutable_result() = info;
    job.mutable_progress()->set_stage("done");
    job.mutable_progress()->set_fraction(1.0);
    job.mutable_progress()->set_eta_s(0.0);
  } else {
    job.set_state(status.error_code() == grpc::StatusCode::CANCELLED ? v1::CANCELLED
                                                                     : v1::FAILED);
    job.mutable_progress()->set_stage(job.state() == v1::CANCELLED ? "cancelled" : "failed");
    *job.mutable_error() = ToErrorStatus(status);
  }
  const Status saved = SaveOutcome(entry, job);
  // The checkpoint and segments are no longer needed once the outcome is durable — and only
  // then: if the record cannot be written, the store still says RUNNING and a restart resumes
  // from them.
  if (!saved.ok()) {
    spdlog::error("{}: the outcome cannot be stored ({}); its work folder is kept",
                  entry.job.name(), saved.message());
  } else {
    std::error_code ec;
    std::filesystem::remove_all(store_.WorkDir(id), ec);
  }
  spdlog::info("{}: {}{}", entry.job.name(), StateName(entry.job.state()),
               status.ok() ? "" : " (" + status.error_message() + ")");
  PublishTerminal(entry);
}

namespace {

// SHA-256 of the spec's deterministic serialisation: what a checkpoint must have been made of.
std::string SpecDigest(const v1::JobSpec& spec) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream raw(&bytes);
    google::protobuf::io::CodedOutputStream out(&raw);
    out.SetSerializationDeterministic(true);
    spec.SerializeToCodedStream(&out);
  }
  return Sha256Hex(bytes);
}

// Size and digest of a finished result file.
Status DescribeResultFile(const std::string& path, const std::string& file_name,
                          v1::ResultInfo* info) {
  StatusOr<std::string> digest = Sha256OfFile(path);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!digest.ok() || ec) return Internal("result: cannot read back '" + path + "'");
  info->set_file_name(file_name);
  info->set_size_bytes(static_cast<std::int64_t>(size));
  info->set_sha256_hex(digest.value());
  return Status::Ok();
}

}  // namespace

StatusOr<v1::ResultInfo> JobManager::RunScene(Entry& entry, const jobs::EngineJob& spec) {
  const std::string id = entry.job.name().substr(5);
  jobs::SceneJobOptions o;
  o.output_path = store_.ResultPath(id);
  o.scene_json = spec.scene_json;
  o.threads = options_.engine_threads;
  o.cancel = &entry.cancel;
  o.interrupt = &interrupt_;
  o.work_dir = store_.WorkDir(id);
  o.job_id = entry.job.name();
  o.spec_digest = SpecDigest(entry.job.spec());
  o.checkpoint_interval_s = options_.checkpoint_interval_s;
  o.progress_interval_s = options_.progress_interval_s;
  o.progress = [this, &entry](const World& w, const jobs::SceneJobProgress& p) {
    OnProgress(entry, &w, [&p](v1::Progress* pr) { jobs::ToProgressProto(p, pr); });
  };
  o.checkpointed = [this, &entry](std::int64_t step) {
    {
      std::lock_guard lock(mu_);
      entry.job.set_checkpoint_step(step);
    }
    if (Status s = SaveEntry(entry); !s.ok()) spdlog::warn("{}: {}", entry.job.name(), s.message());
  };
  StatusOr<jobs::SceneJobResult> result = jobs::RunSceneJob(spec.scene, o);
  if (!result.ok()) return result.status();
  if (!result->refused_checkpoint.empty()) {
    spdlog::warn("{}: {}; it was discarded and the job ran from step 0", entry.job.name(),
                 result->refused_checkpoint);
  }
  v1::ResultInfo info;
  if (Status s = DescribeResultFile(o.output_path, "result.h5", &info); !s.ok()) return s;
  jobs::ToResultProto(result->summary, &info);
  return info;
}

StatusOr<v1::ResultInfo> JobManager::RunLab(Entry& entry, const jobs::EngineJob& spec) {
  const std::string id = entry.job.name().substr(5);
  jobs::LabJob job = spec.lab;
  if (!spec.specimen_job_id.empty()) job.specimen_file = store_.ResultPath(spec.specimen_job_id);
  jobs::LabJobOptions o;
  o.output_path = store_.ResultPath(id);
  o.threads = options_.engine_threads;
  o.cancel = &entry.cancel;
  o.interrupt = &interrupt_;
  o.progress_interval_s = options_.progress_interval_s;
  o.work_dir = store_.WorkDir(id);
  o.job_id = entry.job.name();
  o.spec_digest = SpecDigest(entry.job.spec());
  o.checkpoint_interval_s = options_.checkpoint_interval_s;
  o.checkpointed = [this, &entry](std::int64_t step) {
    {
      std::lock_guard lock(mu_);
      entry.job.set_checkpoint_step(step);
    }
    if (Status s = SaveEntry(entry); !s.ok()) spdlog::warn("{}: {}", entry.job.name(), s.message());
  };
  o.progress = [this, &entry](const World& w, const jobs::LabJobProgress& p) {
    OnProgress(entry, &w, [&p](v1::Progress* pr) { jobs::ToProgressProto(p, pr); });
  };
  // Until the first stage reports: the particles are being placed (or the specimen read).
  const char* first = job.specimen_file.empty() ? "insertion" : "reading the specimen";
  OnProgress(entry, nullptr, [first](v1::Progress* pr) { pr->set_stage(first); });
  StatusOr<jobs::LabJobSummary> r = jobs::RunLabJob(job, o);
  if (!r.ok()) return r.status();
  if (!r->refused_checkpoint.empty()) {
    spdlog::warn("{}: {}; it was discarded and that part of the job ran again from its start",
                 entry.job.name(), r->refused_checkpoint);
  }
  if (r->resumed_tests > 0) {
    spdlog::info("{}: {} finished campaign test(s) taken from their checkpoints",
                 entry.job.name(), r->resumed_tests);
  }
  if (r->approach_steps_shared > 0) {
    spdlog::info("{}: the walls closed once: later tests took over {} steps of approach",
                 entry.job.name(), r->approach_steps_shared);
  }
  if (r->resumed_after_specimen) {
    spdlog::info("{}: resumed after its specimen stage (from its checkpoint)", entry.job.name());
  }
  if (!r->resumed_stage.empty()) {
    spdlog::info("{}: resumed its {} stage{} from its checkpoint at step {}", entry.job.name(),
                 r->resumed_stage,
                 spec.kind == v1::JOB_KIND_CAMPAIGN
                     ? " (test " + std::to_string(r->resumed_test + 1) + ")"
                     : std::string(),
                 r->resumed_from_step);
  }
  v1::ResultInfo info;
  if (Status s = DescribeResultFile(o.output_path, r->file_name, &info); !s.ok()) return s;
  jobs::ToResultProto(r.value(), &info);
  return info;
}

StatusOr<v1::ResultInfo> JobManager::RunTemplate(Entry& entry, const jobs::EngineJob& spec) {
  const std::string id = entry.job.name().substr(5);
  jobs::TemplateJobOptions o;
  o.output_path = store_.ResultPath(id);
  o.job_name = entry.job.name();
  o.work_dir = store_.WorkDir(id);
  o.spec_digest = SpecDigest(entry.job.spec());
  o.cancel = &entry.cancel;
  o.interrupt = &interrupt_;
  const auto start = std::chrono::steady_clock::now();
  o.progress = [this, &entry, start](int done, int total, const std::string& name) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    OnProgress(entry, nullptr, [&](v1::Progress* pr) {
      pr->set_stage("building templates (" + name + ")");
      pr->set_step(done);
      pr->set_total_steps(total);
      pr->set_fraction(static_cast<double>(done) / static_cast<double>(total));
      pr->set_eta_s(elapsed / done * (total - done));
    });
  };
  OnProgress(entry, nullptr, [&](v1::Progress* pr) {
    pr->set_stage(spec.template_build.source == jobs::TemplateBuild::Source::kVirtualSand
                      ? "generating virtual sand"
                      : "building templates");
    pr->set_total_steps(static_cast<std::int64_t>(spec.template_build.names.size()));
  });
  StatusOr<jobs::TemplateJobSummary> r = jobs::RunTemplateJob(spec.template_build, o);
  if (!r.ok()) return r.status();
  if (r->resumed_templates > 0) {
    spdlog::info("{}: {} template(s) taken from its checkpoints", entry.job.name(),
                 r->resumed_templates);
  }
  if (Status s = InstallTemplates(entry.job.name(), r->templates); !s.ok()) return s;
  v1::ResultInfo info;
  if (Status s = DescribeResultFile(o.output_path, "templates.h5", &info); !s.ok()) return s;
  jobs::ToResultProto(r.value(), spec.template_build.names, &info);
  return info;
}

Status JobManager::InstallTemplates(const std::string& job_name,
                                    const std::vector<ShapeTemplate>& built) {
  ServerTemplateCatalog& catalog = *options_.catalog;
  const std::string mark = "created by " + job_name + ":";
  // A rerun after a crash finds what it installed before: those are kept; any other template
  // of the same name makes the job fail before anything is written.
  std::vector<const ShapeTemplate*> todo;
  for (const ShapeTemplate& t : built) {
    const std::string name = "templates/" + t.name;
    if (std::optional<v1::ShapeTemplate> there = catalog.Find(name)) {
      if (there->source().rfind(mark, 0) == 0) continue;
      return AlreadyExists("template '" + name + "' was made meanwhile by another job or file");
    }
    todo.push_back(&t);
  }
  std::error_code ec;
  std::filesystem::create_directories(options_.created_templates_dir, ec);
  for (const ShapeTemplate* t : todo) {
    const std::string path = options_.created_templates_dir + "/" + t->name + ".h5";
    const std::string tmp = path + ".tmp";
    if (Status s = WriteTemplateLibrary(tmp, {*t}); !s.ok()) {
      std::filesystem::remove(tmp, ec);
      return s;
    }
    if (Status moved = RenameDurably(tmp, path); !moved.ok()) {
      std::filesystem::remove(tmp, ec);
      return {moved.code(), "cannot install " + path + ": " + moved.message()};
    }
    if (Status s = catalog.AddCreated(path); !s.ok()) {
      std::filesystem::remove(path, ec);
      return s;
    }
  }
  return Status::Ok();
}

grpc::Status JobManager::DeleteTemplate(const std::string& name) {
  if (name.rfind("templates/", 0) != 0 || !jobs::IsValidTemplateId(name.substr(10))) {
    return InvalidArgumentError("name: '" + name +
                                "' is not a template name; expected templates/{id} with id [a-z0-9-]");
  }
  if (options_.catalog == nullptr) return NotFoundError("name: no template '" + name + "'");
  StatusOr<std::string> file = Status::Ok();
  {
    std::lock_guard lock(mu_);
    for (const auto& [id, e] : jobs_) {
      if (IsTerminal(e->job.state())) continue;
      const std::vector<std::string> named = jobs::TemplatesNamedBy(e->job.spec());
      if (std::find(named.begin(), named.end(), name) != named.end()) {
        return FailedPreconditionError("name: " + name + " is used by jobs/" + id + ", which is " +
                                       StateName(e->job.state()) + "; cancel it or wait for it to end");
      }
    }
    file = options_.catalog->RemoveCreated(name);
  }
  if (!file.ok()) return ToGrpcStatus(file.status());
  std::error_code ec;
  std::filesystem::remove(file.value(), ec);
  if (ec) spdlog::warn("{}: removed from the catalog, but {} stays: {}", name, file.value(), ec.message());
  spdlog::info("{}: deleted", name);
  return grpc::Status::OK;
}

}  // namespace graindem::server
