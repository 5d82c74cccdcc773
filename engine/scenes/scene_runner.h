// Runs a generic scene in-process and writes its HDF5 result file.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "engine/core/status.h"
#include "engine/io/run_file.h"
#include "engine/scenes/scene.h"

namespace graindem {

struct RunProgress {
  std::int64_t step = 0;
  std::int64_t total_steps = 0;
  double time = 0.0;  // simulated [s]
  double kinetic_energy = 0.0;  // [J]
};

struct RunOptions {
  std::string output_path;   // HDF5 file; empty → no file
  std::string scene_json;    // stored verbatim in the file
  int threads = 0;           // 0 → OpenMP default
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const RunProgress&)> progress;  // called at each time-series sample
};

struct RunSummary {
  Index bodies = 0;
  Index walls = 0;
  std::int64_t steps = 0;
  double time_step = 0.0;       // [s]
  double rayleigh_time = 0.0;   // [s]
  double rayleigh_fraction = 0.0;
  double simulated_time = 0.0;  // [s]
  double kinetic_energy_initial = 0.0;  // [J]
  double kinetic_energy_final = 0.0;    // [J]
  double wall_seconds = 0.0;
  double sphere_steps_per_second = 0.0;
  std::int64_t neighbor_rebuilds = 0;
  std::string kernel;
};

StatusOr<RunSummary> RunScene(const SceneDescription& scene, const RunOptions& options);

// What a result file records about the scene (time step, clump types of the bodies, the input).
RunFileMetadata RunMetadataFor(const SceneDescription& scene, const TimeStepChoice& dt,
                               const std::string& scene_json);

}  // namespace graindem
