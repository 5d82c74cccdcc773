// The HDF5 result file of a scene run (layout: docs/hdf5-layout.md). The file is written under
// a temporary name next to the target and renamed only when the run succeeded, so a failed or
// cancelled run never leaves a partial file at the requested path.
#pragma once

#include <memory>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/physics/world.h"
#include "engine/scenes/scene.h"

namespace graindem {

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

}  // namespace graindem
