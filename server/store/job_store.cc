#include "server/store/job_store.h"

#include <algorithm>
#include <chrono>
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
  if (Status s = WriteFileAtomically(JobDir(id) + "/job.pb", bytes); !s.ok()) {
    if (created) fs::remove_all(JobDir(id), ec);  // no empty folder of a job never accepted
    return s;
  }
  // A new folder's entry must be durable too.
  return created ? SyncPath(jobs_dir_) : Status::Ok();
}

std::string JobStore::QuarantineDir() const {
  return fs::path(jobs_dir_).parent_path().string() + "/quarantine";
}

Status JobStore::ProbeWritable() const {
  const std::string probe = fs::path(jobs_dir_).parent_path().string() + "/.store-probe";
  if (Status s = WriteFileAtomically(probe, std::string(4096, 'p')); !s.ok()) return s;
  std::error_code ec;
  fs::remove(probe, ec);
  if (ec) return Internal("job store: cannot remove '" + probe + "': " + ec.message());
  return Status::Ok();
}

bool JobStore::HasFolder(const std::string& job_id) const {
  std::error_code ec;
  const bool exists = fs::exists(JobDir(job_id), ec);
  return exists || ec;  // a folder that cannot even be looked at counts as taken
}

std::vector<v1::Job> JobStore::LoadAll(std::vector<std::string>* problems) const {
  std::vector<v1::Job> jobs;
  auto report = [problems](const std::string& line) {
    if (problems != nullptr) problems->push_back(line);
  };
  // Every filesystem call takes an error_code: one unreadable folder must not stop the start.
  std::error_code ec;
  fs::directory_iterator it(jobs_dir_, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::path folder = it->path();
    std::error_code entry_ec;
    if (!it->is_directory(entry_ec)) continue;
    const std::string path = folder.string() + "/job.pb";
    const std::string id = folder.filename().string();
    std::string why;
    v1::Job job;
    if (!fs::exists(path, entry_ec)) {
      why = entry_ec ? "cannot be looked at (" + entry_ec.message() + ")"
                     : "has no job record (its first save never completed)";
    } else if (StatusOr<std::string> bytes = ReadWholeFile(path); !bytes.ok()) {
      why = "cannot be read (" + bytes.status().message() + ")";
    } else if (!job.ParseFromString(bytes.value()) || job.name() != "jobs/" + id) {
      why = "holds a job record that does not parse as jobs/" + id;
    }
    if (why.empty()) {
      jobs.push_back(std::move(job));
      continue;
    }
    // Set aside, so the id can never resume this folder's checkpoint as another job's.
    const std::string target =
        QuarantineDir() + "/" + id + "." +
        std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count());
    std::error_code move_ec;
    fs::create_directories(QuarantineDir(), move_ec);
    if (!move_ec) fs::rename(folder, target, move_ec);
    if (!move_ec) (void)SyncPath(jobs_dir_);
    report("error: jobs/" + id + ": the folder " + why + "; " +
           (move_ec ? "it cannot be moved aside (" + move_ec.message() +
                          "), so its id stays taken"
                    : "moved to " + target));
  }
  if (ec) report("error: " + jobs_dir_ + ": " + ec.message());
  return jobs;
}

}  // namespace graindem::store
