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

// A bed of rigid clumps of one template under LIGGGHTS `fix multisphere`: `clumps` copies of
// the template inserted at random (insert/pack, random orientations) into the insertion block
// of an open box [0, box.x] × [0, box.y] (floor z = 0 and four side planes), rained under
// 10 g for `fall_steps` and settled under 1 g for `settle_steps` at `settle_time_step`, its
// member positions written, then `timed_steps` more at `time_step` (timed by LIGGGHTS' own
// "Loop time"). Mass and inertia are LIGGGHTS' Monte Carlo estimate of the template (ntry 10⁶).
struct MultisphereBedOptions {
  std::string work_dir;
  std::vector<Vec3> member_offsets;  // [m]
  std::vector<double> member_radii;  // [m]
  double density = 0.0;              // [kg/m³]
  Material material;
  int clumps = 0;
  Vec3 box = Vec3::Zero();                       // x, y of the box; z = height of the domain [m]
  Vec3 insert_lo = Vec3::Zero(), insert_hi = Vec3::Zero();  // insertion block [m]
  double settle_time_step = 0.0;                 // [s]
  long long fall_steps = 0, settle_steps = 0;
  double time_step = 0.0;                        // [s]
  double neighbor_skin = 0.0;                    // [m]
  long long timed_steps = 0;
  int mpi_ranks = 1;
};

struct MultisphereBedResult {
  // Member sphere positions of the settled bed by LIGGGHTS atom id − 1 (the members of one clump
  // have consecutive ids, in template order).
  std::vector<Vec3> member_position;
  int clumps_inserted = 0;
  double loop_seconds = 0.0;  // of the timed run
};

StatusOr<MultisphereBedResult> RunMultisphereBed(const MultisphereBedOptions& options);

}  // namespace graindem::liggghts
