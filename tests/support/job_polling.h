// Reading a job back from a real graindemd in end-to-end tests: once, or polled until a
// condition holds (bounded in time).
#pragma once

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "graindem/v1/jobs.grpc.pb.h"

namespace graindem::testing {

// GetJob; a failed call fails the test (and returns an empty job).
inline v1::Job GetJob(v1::Jobs::Stub& jobs, const std::string& name) {
  grpc::ClientContext ctx;
  v1::GetJobRequest req;
  req.set_name(name);
  v1::Job job;
  EXPECT_TRUE(jobs.GetJob(&ctx, req, &job).ok());
  return job;
}

// Polls until `done(job)` (every 10 ms, at most `seconds`) and returns the job last read.
template <class Pred>
v1::Job WaitForJob(v1::Jobs::Stub& jobs, const std::string& name, Pred done,
                   double seconds = 20.0) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  v1::Job job = GetJob(jobs, name);
  while (!done(job) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    job = GetJob(jobs, name);
  }
  return job;
}

}  // namespace graindem::testing
