// The durable job table (server/store/job_store.h): records read back as saved, and a folder
// that holds no readable record is set aside with a reason, never taken for a job.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "server/store/job_store.h"
#include "tests/support/test_dir.h"

namespace graindem::store {
namespace {

namespace fs = std::filesystem;

v1::Job SomeJob(const std::string& id) {
  v1::Job job;
  job.set_name("jobs/" + id);
  job.set_display_name("drop " + id);
  job.set_kind(v1::JOB_KIND_SCENE);
  job.set_state(v1::RUNNING);
  job.set_create_time_unix_ms(1765900000000);
  job.set_checkpoint_step(1200);
  job.mutable_spec()->set_scene_json("{\"duration_s\": 0.01}");
  return job;
}

TEST(JobStore, ASavedJobReadsBackByteForByte) {
  const auto dir = graindem::testing::FreshTestDir("graindem-store-");
  StatusOr<JobStore> store = JobStore::Open(dir.string());
  ASSERT_TRUE(store.ok()) << store.status().message();
  EXPECT_TRUE(fs::is_directory(dir / "jobs"));
  EXPECT_FALSE(store->HasFolder("job-a"));
  ASSERT_TRUE(store->Save(SomeJob("job-a")).ok());
  v1::Job later = SomeJob("job-b");
  later.set_state(v1::SUCCEEDED);
  ASSERT_TRUE(store->Save(later).ok());
  // A second save replaces the first.
  later.set_display_name("renamed");
  ASSERT_TRUE(store->Save(later).ok());
  EXPECT_TRUE(store->HasFolder("job-a"));
  EXPECT_EQ(store->ResultPath("job-a"), store->JobDir("job-a") + "/result.h5");
  EXPECT_EQ(store->WorkDir("job-a"), store->JobDir("job-a") + "/work");

  std::vector<std::string> problems;
  std::vector<v1::Job> jobs = store->LoadAll(&problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(jobs.size(), 2u);
  std::sort(jobs.begin(), jobs.end(),
            [](const v1::Job& a, const v1::Job& b) { return a.name() < b.name(); });
  EXPECT_EQ(jobs[0].SerializeAsString(), SomeJob("job-a").SerializeAsString());
  EXPECT_EQ(jobs[1].SerializeAsString(), later.SerializeAsString());
  EXPECT_FALSE(fs::exists(store->JobDir("job-a") + "/job.pb.tmp"));
}

TEST(JobStore, FoldersWithoutAReadableRecordAreQuarantinedWithTheReason) {
  const auto dir = graindem::testing::FreshTestDir("graindem-store-");
  StatusOr<JobStore> store = JobStore::Open(dir.string());
  ASSERT_TRUE(store.ok());
  ASSERT_TRUE(store->Save(SomeJob("job-good")).ok());
  fs::create_directories(store->JobDir("job-empty"));           // first save never completed
  fs::create_directories(store->JobDir("job-garbage"));
  std::ofstream(store->JobDir("job-garbage") + "/job.pb") << "not a protobuf \xff\xff\xff";
  ASSERT_TRUE(store->Save(SomeJob("job-renamed")).ok());       // a record naming another job
  fs::rename(store->JobDir("job-renamed"), store->JobDir("job-other"));

  std::vector<std::string> problems;
  const std::vector<v1::Job> jobs = store->LoadAll(&problems);
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].name(), "jobs/job-good");
  ASSERT_EQ(problems.size(), 3u);
  auto reported = [&problems](const std::string& id, const std::string& why) {
    for (const std::string& p : problems) {
      if (p.find("jobs/" + id + ":") != std::string::npos && p.find(why) != std::string::npos &&
          p.find("moved to") != std::string::npos) {
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(reported("job-empty", "has no job record"));
  EXPECT_TRUE(reported("job-garbage", "does not parse"));
  EXPECT_TRUE(reported("job-other", "does not parse as jobs/job-other"));
  // Set aside: the ids are free again, the folders kept under quarantine/.
  for (const char* id : {"job-empty", "job-garbage", "job-other"}) {
    EXPECT_FALSE(store->HasFolder(id)) << id;
  }
  int kept = 0;
  for (const auto& e : fs::directory_iterator(store->QuarantineDir())) {
    (void)e;
    ++kept;
  }
  EXPECT_EQ(kept, 3);
  EXPECT_EQ(store->QuarantineDir(), (dir / "quarantine").string());
  // A second start finds only the good job and nothing to report.
  problems.clear();
  EXPECT_EQ(store->LoadAll(&problems).size(), 1u);
  EXPECT_TRUE(problems.empty());
}

}  // namespace
}  // namespace graindem::store
