#include "engine/scenes/scene_runner.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "engine/io/run_file.h"
#include "engine/scenes/stage.h"

namespace graindem {

RunFileMetadata RunMetadataFor(const SceneDescription& scene, const TimeStepChoice& dt,
                               const std::string& scene_json) {
  RunFileMetadata meta;
  meta.scene_json = scene_json;
  meta.rayleigh_time = dt.rayleigh_time;
  meta.rayleigh_fraction = dt.fraction;
  meta.body_clump_type.assign(scene.spheres.size(), -1);
  for (const ClumpSpec& c : scene.clumps) meta.body_clump_type.push_back(c.type);
  for (const ClumpType& t : scene.clump_types) meta.clump_type_names.push_back(t.name);
  return meta;
}

StatusOr<RunSummary> RunScene(const SceneDescription& scene, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  StatusOr<TimeStepChoice> dt = ChooseTimeStep(scene);
  if (!dt.ok()) return dt.status();
  StatusOr<World> built = BuildWorld(scene);
  if (!built.ok()) return built.status();
  World& world = built.value();

  const auto steps = static_cast<std::int64_t>(std::llround(scene.duration / dt->time_step));
  auto every = [&](double interval, std::int64_t fallback) -> std::int64_t {
    if (interval <= 0.0) return fallback;
    return std::max<std::int64_t>(1, std::llround(interval / dt->time_step));
  };
  const std::int64_t ts_every = every(scene.output.timeseries_interval,
                                      std::max<std::int64_t>(1, steps / 1000));
  const std::int64_t frame_every = every(scene.output.trajectory_interval, 0);

  std::unique_ptr<RunFileWriter> writer;
  if (!options.output_path.empty()) {
    auto w = RunFileWriter::Create(options.output_path, world,
                                   RunMetadataFor(scene, dt.value(), options.scene_json));
    if (!w.ok()) return w.status();
    writer = std::move(w.value());
  }

  RunSummary summary;
  summary.bodies = world.bodies().size();
  summary.walls = static_cast<Index>(world.walls().size());
  summary.time_step = dt->time_step;
  summary.rayleigh_time = dt->rayleigh_time;
  summary.rayleigh_fraction = dt->fraction;
  summary.kernel = world.kernel_name();

  const auto start = std::chrono::steady_clock::now();
  // Initial state: forces at t = 0, then the first record.
  world.UpdateNeighbors();
  world.ComputeForces();
  summary.kinetic_energy_initial =
      world.TranslationalKineticEnergy() + world.RotationalKineticEnergy();

  auto record_series = [&](World& wd, std::int64_t) -> Status {
    if (options.progress) {
      options.progress(RunProgress{wd.step_count(), steps, wd.time(),
                                   wd.TranslationalKineticEnergy() + wd.RotationalKineticEnergy()});
    }
    return writer ? writer->AppendTimeSeries(wd) : Status::Ok();
  };
  auto record_frame = [&](World& wd, std::int64_t) -> Status {
    return writer ? writer->AppendFrame(wd, scene.output.contacts) : Status::Ok();
  };
  if (Status s = record_series(world, 0); !s.ok()) return s;
  if (Status s = record_frame(world, 0); !s.ok()) return s;

  Stage stage("scene", steps);
  AddDynamicsElements(stage);
  if (options.cancel) stage.Add(MakeCancellationCheck(options.cancel, 100));
  stage.Add(MakePeriodic("timeseries", ts_every, record_series));
  if (writer && frame_every > 0) stage.Add(MakePeriodic("trajectory", frame_every, record_frame));
  if (Status s = stage.Run(world); !s.ok()) return s;

  // The final state is always in the file.
  if (ts_every <= 0 || steps % ts_every != 0) {
    if (Status s = record_series(world, steps); !s.ok()) return s;
  }
  if (frame_every <= 0 || steps % frame_every != 0) {
    if (Status s = record_frame(world, steps); !s.ok()) return s;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (writer) {
    if (Status s = writer->Commit(world, wall); !s.ok()) return s;
  }
  summary.steps = world.step_count();
  summary.simulated_time = world.time();
  summary.kinetic_energy_final =
      world.TranslationalKineticEnergy() + world.RotationalKineticEnergy();
  summary.wall_seconds = wall;
  summary.sphere_steps_per_second =
      wall > 0.0 ? static_cast<double>(summary.steps) * world.members().size() / wall : 0.0;
  summary.neighbor_rebuilds = world.neighbors().rebuild_count();
  return summary;
}

}  // namespace graindem
