#include "server/store/job_store.h"

#include <algorithm>
#include <filesystem>

#include "server/store/atomic_file.h"

namespace graindem::store {

namespace fs = std::filesystem;

StatusOr<JobStore> JobStore::Open(const std::string& data_dir) {
  const std::string jobs = data_dir + "/jobs";
  std::error_code ec;
  fs::create_directories(jobs, ec);
  if (ec) return InvalidArgument("--data-dir: cannot create '" + jobs + "': " + ec.message());
  return JobStore(jobs);
}

std::string JobStore::JobDir(const std::string& job_id) const { return jobs_dir_ + "/" + job_id; }
std::string JobStore::ResultPath(const std::string& job_id) const {
  return JobDir(job_id) + "/result.h5";
}
std::string JobStore::WorkDir(const std::string& job_id) const {
  return JobDir(job_id) + "/work";
}

Status JobStore::Save(const v1::Job& job) const {
  const std::string id = job.name().substr(job.name().find('/') + 1);
  std::error_code ec;
  const bool created = fs::create_directories(JobDir(id), ec);
  if (ec) return Internal("job store: cannot create '" + JobDir(id) + "': " + ec.message());
  std::string bytes;
  if (!job.SerializeToString(&bytes)) return Internal("job store: cannot serialise " + job.name());
  if (Status s = WriteFileAtomically(JobDir(id) + "/job.pb", bytes); !s.ok()) return s;
  // A new folder's entry must be durable too.
  return created ? SyncPath(jobs_dir_) : Status::Ok();
}

std::vector<v1::Job> JobStore::LoadAll(std::vector<std::string>* problems) const {
  std::vector<v1::Job> jobs;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(jobs_dir_, ec)) {
    if (!entry.is_directory()) continue;
    const std::string path = entry.path().string() + "/job.pb";
    if (!fs::exists(path)) continue;  // a folder whose first save never completed
    StatusOr<std::string> bytes = ReadWholeFile(path);
    v1::Job job;
    if (!bytes.ok() || !job.ParseFromString(bytes.value()) ||
        job.name() != "jobs/" + entry.path().filename().string()) {
      if (problems != nullptr) problems->push_back(path + ": unreadable job record, skipped");
      continue;
    }
    jobs.push_back(std::move(job));
  }
  if (ec && problems != nullptr) problems->push_back(jobs_dir_ + ": " + ec.message());
  return jobs;
}

}  // namespace graindem::store
