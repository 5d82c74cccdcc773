// The durable job table: one folder per job under `<data-dir>/jobs/<job_id>/` holding job.pb
// (the Job resource as binary protobuf, replaced atomically on every state change), the result
// file and the work folder (checkpoint and result segments). No database: a job is accepted
// only after its job.pb is on disk, and a restart reads every folder back.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "graindem/v1/jobs.pb.h"

namespace graindem::store {

class JobStore {
 public:
  // Creates `<data_dir>/jobs` if needed.
  static StatusOr<JobStore> Open(const std::string& data_dir);

  Status Save(const v1::Job& job) const;
  // Every stored job. A folder whose record cannot be read (or that has none: its first save
  // never completed) is moved to `<data-dir>/quarantine/<job_id>.<unix ms>` so its id is free
  // and its checkpoint can never be taken for a new job's; each is reported in `problems`.
  // Where it cannot be moved it stays, and HasFolder keeps its id from being reused.
  std::vector<v1::Job> LoadAll(std::vector<std::string>* problems) const;
  bool HasFolder(const std::string& job_id) const;
  std::string QuarantineDir() const;
  // A small durable write (4 KiB, temp + fsync + rename + folder fsync) and removal of
  // `<data-dir>/.store-probe`: OK when the store can take a job record now; the error otherwise
  // (RESOURCE_EXHAUSTED on a full disk).
  Status ProbeWritable() const;

  std::string JobDir(const std::string& job_id) const;
  std::string ResultPath(const std::string& job_id) const;
  std::string WorkDir(const std::string& job_id) const;

 private:
  explicit JobStore(std::string jobs_dir) : jobs_dir_(std::move(jobs_dir)) {}
  std::string jobs_dir_;
};

}  // namespace graindem::store
