// The receiving end of a WatchJob stream as the job manager sees it. Publish is called on the
// engine thread and must return at once: implementations keep only the newest update
// (conflation), so a slow reader never holds the engine back.
#pragma once

#include <limits>

#include "graindem/v1/jobs.pb.h"

namespace graindem::server {

class WatchSink {
 public:
  explicit WatchSink(double force_chain_interval_s)
      : force_chain_interval_s_(force_chain_interval_s) {}
  virtual ~WatchSink() = default;
  WatchSink(const WatchSink&) = delete;
  WatchSink& operator=(const WatchSink&) = delete;

  virtual void Publish(const v1::JobUpdate& update) = 0;

  // Snapshot cadence in simulated seconds (0: none) and, touched only by the job's engine
  // thread, the simulated time of the last snapshot sent.
  double force_chain_interval_s() const { return force_chain_interval_s_; }
  double last_force_chain_time_s = -std::numeric_limits<double>::infinity();

 private:
  double force_chain_interval_s_;
};

}  // namespace graindem::server
