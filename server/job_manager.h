// The job manager: the in-memory job table over the durable store, the FIFO queue, the worker
// threads that run jobs through the job runner, cancellation, idempotent submission, live
// updates for watchers, and recovery after a restart (queued and running jobs are queued
// again; running ones resume from their checkpoint). Every method returns at once except
// Submit and Cancel, which wait for the job record to reach the disk.
#pragma once

#include <grpcpp/support/status.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "engine/physics/world.h"
#include "graindem/v1/jobs.pb.h"
#include "server/job_validation.h"
#include "server/jobs/job_from_spec.h"
#include "server/server_template_catalog.h"
#include "server/jobs/scene_job_runner.h"
#include "server/store/job_store.h"
#include "server/watch_sink.h"

namespace graindem::server {

struct JobManagerOptions {
  int workers = 1;                      // jobs run at the same time
  int engine_threads = 1;               // OpenMP threads per job
  int queue_limit = 64;                 // queued jobs; beyond → RESOURCE_EXHAUSTED
  double checkpoint_interval_s = 30.0;  // wall clock [s]
  double progress_interval_s = 0.05;    // wall clock between live updates [s]
  int max_strong_contacts = 5000;       // per force-chain snapshot
  // A job found RUNNING at start-up after this many attempts in a row crashed the server (drains
  // in between reset the count): it is marked FAILED (quarantined) instead of being run again.
  int max_attempts = 3;
  // Wall-clock time between probes of the store's writability (a 4 KiB durable write in the
  // data dir) [s]; a failed save probes at once. While a probe fails the server is not ready.
  double store_probe_interval_s = 5.0;
  ProblemLimits limits;
  // Specimen templates and template jobs; null → plain spheres only, no template jobs.
  ServerTemplateCatalog* catalog = nullptr;
  std::string created_templates_dir;    // where template jobs install their templates
};

class JobManager {
 public:
  // Reads the store back; `log` receives one line per recovered or skipped job.
  JobManager(store::JobStore store, JobManagerOptions options, std::vector<std::string>* log);
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  void Start();
  // Stops accepting jobs, asks running jobs to checkpoint and stop (they resume after a
  // restart), and joins the workers.
  void Shutdown();

  grpc::Status Submit(const v1::SubmitJobRequest& request, v1::Job* out);
  grpc::Status Get(const std::string& name, v1::Job* out) const;
  grpc::Status List(const v1::ListJobsRequest& request, v1::ListJobsResponse* out) const;
  grpc::Status Cancel(const std::string& name, v1::Job* out);
  // Removes a template made by a template job; FAILED_PRECONDITION while a QUEUED or RUNNING
  // job names it, or for library templates.
  grpc::Status DeleteTemplate(const std::string& name);
  // The result file of a SUCCEEDED job.
  grpc::Status Result(const std::string& name, std::string* path, v1::ResultInfo* info) const;
  // Registers `sink` and returns the job as it is now (without its spec).
  grpc::Status Watch(const std::string& name, std::shared_ptr<WatchSink> sink, v1::Job* now);
  void Unwatch(const std::string& name, const WatchSink* sink);

  const JobManagerOptions& options() const { return options_; }

  // Counts for metrics and health checks, taken under one lock.
  struct Stats {
    std::map<v1::JobState, int> jobs_by_state;  // every job in the table
    int queue_length = 0;                       // jobs waiting for a worker
    int watchers = 0;                           // open WatchJob streams
    bool accepting = false;                     // started and not shutting down
    bool store_writable = true;                 // the last store probe succeeded
    std::string store_problem;                  // why not, when not
    int quarantined_records = 0;  // job folders set aside at start (unreadable, no record)
    int quarantined_jobs = 0;     // jobs failed at start after --max-attempts crashed runs
    bool ready() const { return accepting && store_writable; }
  };
  Stats stats() const;

 private:
  struct Entry {
    v1::Job job;
    std::atomic<bool> cancel{false};
    std::mutex save_mutex;  // orders the saves of one job
    std::vector<std::shared_ptr<WatchSink>> watchers;
  };

  void WorkerLoop();
  // Probes the store every store_probe_interval_s, and at once when ProbeStoreSoon is called.
  void ProbeLoop();
  void ProbeStoreSoon();
  void RunJob(Entry& entry);
  // Updates the job's progress with `fill` and publishes it (and a force-chain snapshot where a
  // watcher is due for one).
  // `world` null: no snapshot (template jobs).
  void OnProgress(Entry& entry, const World* world, const std::function<void(v1::Progress*)>& fill);
  StatusOr<v1::ResultInfo> RunScene(Entry& entry, const jobs::EngineJob& spec);
  StatusOr<v1::ResultInfo> RunLab(Entry& entry, const jobs::EngineJob& spec);
  StatusOr<v1::ResultInfo> RunTemplate(Entry& entry, const jobs::EngineJob& spec);
  // Writes each built template to created_templates_dir/{id}.h5 and adds it to the catalog.
  Status InstallTemplates(const std::string& job_name, const std::vector<ShapeTemplate>& built);
  // Writes the newest state of the job (copied under the lock) to the store.
  Status SaveEntry(Entry& entry);
  // Stores a job's outcome, then (stored or not) makes it the job's in memory: what GetJob
  // shows as finished is on disk unless the store failed (logged).
  Status SaveOutcome(Entry& entry, const v1::Job& job);
  void PublishTerminal(Entry& entry);
  Entry* Find(const std::string& name, grpc::Status* status) const;
  std::string NewJobId();

  store::JobStore store_;
  JobManagerOptions options_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, std::unique_ptr<Entry>> jobs_;  // by job id
  std::unordered_map<std::string, std::string> by_request_id_;
  std::deque<std::string> queue_;
  bool accepting_ = true;
  bool stopping_ = false;
  std::atomic<bool> interrupt_{false};
  std::uint64_t id_counter_ = 0;
  std::vector<std::thread> workers_;
  std::thread prober_;
  std::condition_variable probe_cv_;
  bool probe_now_ = false;  // under mu_
  bool store_writable_ = true;  // under mu_
  std::string store_problem_;   // under mu_
  int quarantined_records_ = 0;
  int quarantined_jobs_ = 0;
};

// A job as shown to watchers and lists: everything but the (possibly large) spec.
v1::Job WithoutSpec(const v1::Job& job);
bool IsTerminal(v1::JobState state);

}  // namespace graindem::server
