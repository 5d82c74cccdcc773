// Drives LIGGGHTS 3.8 (Debian package `liggghts`) on the same scene as graindem, for
// cross-checks (tests/engine/test_liggghts_crosscheck.cc) and benchmarks (bench/). It writes a
// data file and an input script from a SceneDescription (spheres; axis-aligned plane walls),
// runs `liggghts` and reads the final state back at full precision.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/scenes/scene.h"

namespace graindem::liggghts {

struct Options {
  std::string work_dir;      // created if missing
  long long steps = 0;
  double time_step = 0.0;    // [s]
  double neighbor_skin = 0.0;  // [m]
  int mpi_ranks = 1;         // > 1 runs under mpirun
  int neighbor_every = 1;    // neigh_modify every
};

struct AtomState {
  Vec3 position, velocity, angular_velocity;
};

struct Result {
  std::vector<AtomState> atoms;  // by graindem body index
  double loop_seconds = 0.0;     // LIGGGHTS' own "Loop time of …"
};

// True when a `liggghts` executable is on PATH.
bool Available();
StatusOr<Result> Run(const SceneDescription& scene, const Options& options);

}  // namespace graindem::liggghts
