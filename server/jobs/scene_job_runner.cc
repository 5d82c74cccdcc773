#include "server/jobs/scene_job_runner.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "engine/io/run_file.h"
#include "engine/scenes/stage.h"
#include "server/jobs/checkpoint_file.h"
#include "server/jobs/result_segments.h"
#include "engine/io/durable_file.h"

namespace graindem::jobs {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Runs `fn` when the world's step count (not the stage's) is a multiple of `interval`, so a
// stage resumed at any step keeps the records on the same steps as an uninterrupted run.
std::unique_ptr<StepElement> EveryWorldStep(const char* name, std::int64_t interval,
                                            std::function<Status(World&)> fn) {
  return MakePeriodic(
      name, interval, [fn = std::move(fn)](World& world, std::int64_t) { return fn(world); },
      StepCount::kWorld);
}

// How often (in steps) the clock and the flags are looked at: cheap enough to be invisible
// next to a step, frequent enough to react within milliseconds.
constexpr std::int64_t kPollSteps = 100;

}  // namespace

std::string CheckpointPath(const std::string& work_dir) { return work_dir + "/checkpoint.bin"; }

std::string SegmentPath(const std::string& work_dir, int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "/segment-%04d.h5", index);
  return work_dir + name;
}

StatusOr<SceneJobResult> RunSceneJob(const SceneDescription& scene,
                                     const SceneJobOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  StatusOr<TimeStepChoice> dt = ChooseTimeStep(scene);
  if (!dt.ok()) return dt.status();
  StatusOr<World> built = BuildWorld(scene);
  if (!built.ok()) return built.status();
  World& world = built.value();

  // Steps: duration / dt rounded; time series and frames at their cadence plus the last step.
  const auto steps = static_cast<std::int64_t>(std::llround(scene.duration / dt->time_step));
  auto every = [&](double interval, std::int64_t fallback) -> std::int64_t {
    if (interval <= 0.0) return fallback;
    return std::max<std::int64_t>(1, std::llround(interval / dt->time_step));
  };
  const std::int64_t ts_every =
      every(scene.output.timeseries_interval, std::max<std::int64_t>(1, steps / 1000));
  const std::int64_t frame_every = every(scene.output.trajectory_interval, 0);

  const bool segmented = !options.work_dir.empty();
  const bool with_file = !options.output_path.empty();
  SceneJobResult result;
  Checkpoint progress_state;  // segments committed, compute time, initial energy
  if (segmented) {
    std::error_code ec;
    std::filesystem::create_directories(options.work_dir, ec);
    if (ec) return Internal("work folder '" + options.work_dir + "': " + ec.message());
    StatusOr<Checkpoint> saved = ReadCheckpointFile(CheckpointPath(options.work_dir));
    if (saved.status().code() == StatusCode::kDataLoss ||
        (saved.ok() && (saved->job_id != options.job_id || saved->spec_digest != options.spec_digest))) {
      // Another job's (or another spec's) state must never continue as this one's; one that
      // cannot be read (another build's format, a damaged disk) is no start either. The run
      // from step 0 gives the same result.
      result.refused_checkpoint =
          !saved.ok() ? "the checkpoint in the work folder cannot be read (" +
                            saved.status().message() + ")"
          : saved->job_id != options.job_id
              ? "the checkpoint in the work folder is of '" + saved->job_id + "', not '" + options.job_id + "'"
              : "the checkpoint in the work folder is of another spec (digest " +
                    saved->spec_digest.substr(0, 12) + "…, this job's " +
                    options.spec_digest.substr(0, 12) + "…)";
      std::filesystem::remove_all(options.work_dir, ec);
      std::filesystem::create_directories(options.work_dir, ec);
      if (ec) return Internal("work folder '" + options.work_dir + "': " + ec.message());
      saved = NotFound("refused");
    }
    if (saved.ok()) {
      if (Status s = world.ImportState(saved->state); !s.ok()) {
        return Status(StatusCode::kDataLoss, "checkpoint does not fit the scene: " + s.message());
      }
      progress_state = std::move(saved.value());
      progress_state.state = WorldState{};
      result.resumed = true;
      result.resumed_from_step = world.step_count();
    } else if (saved.status().code() != StatusCode::kNotFound) {
      return saved.status();
    }
  }

  const RunFileMetadata meta = RunMetadataFor(scene, dt.value(), options.scene_json);
  std::unique_ptr<RunFileWriter> writer;
  auto open_writer = [&]() -> Status {
    if (!with_file) return Status::Ok();
    const std::string path = segmented
                                 ? SegmentPath(options.work_dir, progress_state.segments_committed)
                                 : options.output_path;
    auto w = RunFileWriter::Create(path, world, meta);
    if (!w.ok()) return w.status();
    writer = std::move(w.value());
    return Status::Ok();
  };
  if (Status s = open_writer(); !s.ok()) return s;

  RunSummary& summary = result.summary;
  summary.bodies = world.bodies().size();
  summary.walls = static_cast<Index>(world.walls().size());
  summary.time_step = dt->time_step;
  summary.rayleigh_time = dt->rayleigh_time;
  // Under the contact rule dt->fraction is of t_crit; the summary keeps the step / t_R.
  summary.rayleigh_fraction =
      dt->rule == TimeStepRule::kRayleigh ? dt->fraction : dt->time_step / dt->rayleigh_time;
  summary.time_step_rule = dt->Describe();
  summary.kernel = world.kernel_name();

  const auto start = Clock::now();
  auto segment_start = start;
  auto last_checkpoint = start;
  auto last_progress = start - std::chrono::hours(1);
  const std::int64_t first_step = world.step_count();

  auto report = [&](const World& wd, bool force) {
    if (!options.progress) return;
    if (!force && SecondsSince(last_progress) < options.progress_interval_s) return;
    last_progress = Clock::now();
    SceneJobProgress p;
    p.step = wd.step_count();
    p.total_steps = steps;
    p.time = wd.time();
    p.duration = static_cast<double>(steps) * dt->time_step;
    p.kinetic_energy = wd.TranslationalKineticEnergy() + wd.RotationalKineticEnergy();
    const double elapsed = SecondsSince(start);
    const auto done = static_cast<double>(p.step - first_step);
    p.steps_per_second = elapsed > 0.0 ? done / elapsed : 0.0;
    p.eta_seconds = p.steps_per_second > 0.0
                        ? static_cast<double>(steps - p.step) / p.steps_per_second
                        : 0.0;
    options.progress(wd, p);
  };
  auto record_series = [&](World& wd) -> Status {
    report(wd, false);
    return writer ? writer->AppendTimeSeries(wd) : Status::Ok();
  };
  auto record_frame = [&](World& wd) -> Status {
    return writer ? writer->AppendFrame(wd, scene.output.contacts) : Status::Ok();
  };

  if (!result.resumed) {
    // Initial state: forces at t = 0, then the first record.
    world.UpdateNeighbors();
    world.ComputeForces();
    progress_state.kinetic_energy_initial =
        world.TranslationalKineticEnergy() + world.RotationalKineticEnergy();
    if (Status s = record_series(world); !s.ok()) return s;
    if (Status s = record_frame(world); !s.ok()) return s;
  }
  summary.kinetic_energy_initial = progress_state.kinetic_energy_initial;

  // Commits the current segment, then the checkpoint that names it, then opens the next
  // segment: a crash between any two of these leaves a consistent (older) checkpoint.
  auto checkpoint = [&](World& wd) -> Status {
    if (writer) {
      if (Status s = writer->Commit(wd, SecondsSince(segment_start)); !s.ok()) return s;
      const std::string path = SegmentPath(options.work_dir, progress_state.segments_committed);
      if (Status s = SyncPath(path); !s.ok()) return s;
      writer.reset();
    }
    Checkpoint c;
    c.job_id = options.job_id;
    c.spec_digest = options.spec_digest;
    c.state = wd.ExportState();
    c.segments_committed = progress_state.segments_committed + (with_file ? 1 : 0);
    c.compute_seconds = progress_state.compute_seconds + SecondsSince(segment_start);
    c.kinetic_energy_initial = progress_state.kinetic_energy_initial;
    if (Status s = WriteCheckpointFile(CheckpointPath(options.work_dir), c); !s.ok()) return s;
    progress_state.segments_committed = c.segments_committed;
    progress_state.compute_seconds = c.compute_seconds;
    segment_start = Clock::now();
    last_checkpoint = segment_start;
    if (options.checkpointed) options.checkpointed(wd.step_count());
    return open_writer();
  };
  auto housekeeping = [&](World& wd) -> Status {
    const bool interrupted =
        options.interrupt != nullptr && options.interrupt->load(std::memory_order_relaxed);
    if (segmented && wd.step_count() < steps &&
        (interrupted || (options.checkpoint_interval_s > 0.0 &&
                         SecondsSince(last_checkpoint) >= options.checkpoint_interval_s))) {
      if (Status s = checkpoint(wd); !s.ok()) return s;
    }
    if (interrupted) {
      return Status(StatusCode::kUnavailable,
                    "interrupted at step " + std::to_string(wd.step_count()) +
                        (segmented ? "; the job resumes from this step" : ""));
    }
    return Status::Ok();
  };

  Stage stage("scene", steps - world.step_count());
  AddDynamicsElements(stage);
  if (options.cancel) stage.Add(MakeCancellationCheck(options.cancel, kPollSteps));
  stage.Add(EveryWorldStep("timeseries", ts_every, record_series));
  if (writer && frame_every > 0) stage.Add(EveryWorldStep("trajectory", frame_every, record_frame));
  if (options.interrupt != nullptr || segmented) {
    stage.Add(EveryWorldStep("checkpoint", kPollSteps, housekeeping));
  }
  if (Status s = stage.Run(world); !s.ok()) return s;

  // The final state is always in the file.
  if (ts_every <= 0 || steps % ts_every != 0) {
    if (Status s = record_series(world); !s.ok()) return s;
  }
  if (frame_every <= 0 || steps % frame_every != 0) {
    if (Status s = record_frame(world); !s.ok()) return s;
  }
  const double segment_wall = SecondsSince(segment_start);
  if (writer) {
    if (Status s = writer->Commit(world, segment_wall); !s.ok()) return s;
    writer.reset();
    if (segmented) {
      std::vector<std::string> parts;
      for (int k = 0; k <= progress_state.segments_committed; ++k) {
        parts.push_back(SegmentPath(options.work_dir, k));
      }
      if (Status s = MergeResultSegments(parts, options.output_path); !s.ok()) return s;
    }
  }
  report(world, true);
  const double wall = progress_state.compute_seconds + segment_wall;
  summary.steps = world.step_count();
  summary.simulated_time = world.time();
  summary.kinetic_energy_final =
      world.TranslationalKineticEnergy() + world.RotationalKineticEnergy();
  summary.wall_seconds = wall;
  summary.sphere_steps_per_second =
      wall > 0.0 ? static_cast<double>(summary.steps) * world.members().size() / wall : 0.0;
  summary.neighbor_rebuilds = world.neighbors().rebuild_count();
  return result;
}

}  // namespace graindem::jobs
