// A fresh, empty folder for the running GoogleTest test: <tmp>/<prefix><test name>_<pid>, emptied
// if a previous run left it. The process id keeps two test runs on one machine (two checkouts'
// ctest at once) out of each other's folders. Fixtures remove it again in TearDown unless the
// test failed.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace graindem::testing {

inline std::filesystem::path FreshTestDir(const std::string& prefix) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
       std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace graindem::testing
