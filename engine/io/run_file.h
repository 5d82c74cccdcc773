// The HDF5 result file of a scene run (layout: docs/hdf5-layout.md). The file is written under
// a temporary name next to the target and renamed only when the run succeeded, so a failed or
// cancelled run never leaves a partial file at the requested path.
#pragma once

#include <memory>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/io/file_info.h"
#include "engine/physics/world.h"
#include "engine/scenes/scene.h"

namespace graindem {

inline constexpr const char* kRunFileFormat = "graindem.run";

struct RunFileMetadata {
  std::string scene_json;  // the input, verbatim
  double rayleigh_time = 0.0;
  double rayleigh_fraction = 0.0;
  std::string time_step_rule;  // TimeStepChoice::Describe(): the step and what limits it
  std::vector<std::int64_t> body_clump_type;  // per body: clump type index, −1 plain sphere
  std::vector<std::string> clump_type_names;
};

// What a result file records about the scene (time step, clump types of the bodies, the input).
RunFileMetadata RunMetadataFor(const SceneDescription& scene, const TimeStepChoice& dt,
                               const std::string& scene_json);

class RunFileWriter {
 public:
  // Creates `path + ".tmp"`; fails if the folder does not exist or is not writable.
  static StatusOr<std::unique_ptr<RunFileWriter>> Create(const std::string& path,
                                                         const World& world,
                                                         const RunFileMetadata& meta);
  ~RunFileWriter();
  RunFileWriter(const RunFileWriter&) = delete;
  RunFileWriter& operator=(const RunFileWriter&) = delete;

  Status AppendTimeSeries(const World& world);
  Status AppendFrame(const World& world, bool with_contacts);
  // Final attributes, close, rename to the target path.
  Status Commit(const World& world, double wall_seconds);
  // Close and delete the temporary file (also done by the destructor if not committed).
  void Abandon();

 private:
  struct Impl;
  explicit RunFileWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A run file read back without its trajectory and contacts (viewers read those through the
// XDMF sidecar): the time series, the walls' names, the run's parameters and totals.
struct RunTimeSeries {
  std::vector<double> time_s;
  std::vector<std::int64_t> step;
  std::vector<double> kinetic_energy_translational_j;
  std::vector<double> kinetic_energy_rotational_j;
  std::vector<std::int64_t> contact_count;  // contacts with overlap > 0
  size_t walls = 0;
  std::vector<std::vector<Vec3>> wall_force_n;     // [sample][wall], on the wall from the spheres
  std::vector<std::vector<Vec3>> wall_position_m;  // [sample][wall], the wall's reference point
};

struct RunFileContents {
  std::string scene_json;  // the input, verbatim
  std::string kernel;
  std::string time_step_rule;
  double time_step_s = 0.0;
  double rayleigh_time_s = 0.0;
  double rayleigh_fraction = 0.0;
  double neighbor_skin_m = 0.0;
  std::int64_t steps = 0;
  double simulated_time_s = 0.0;
  double wall_time_s = 0.0;
  std::int64_t neighbor_rebuilds = 0;
  std::vector<std::string> wall_names;  // one per wall, in the world's order
  RunTimeSeries timeseries;
  FileAttributes attributes;  // of the root, for parameter listings
};

// NotFound when there is no file; InvalidArgument when it is not a committed run file (format
// graindem.run) or cannot be read.
StatusOr<RunFileContents> ReadRunFile(const std::string& path);

}  // namespace graindem
