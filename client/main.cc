// graindem: command-line client. `run --local` runs a scene in-process (no server) through the
// same job runner the server uses (server/jobs/scene_job_runner.h), so a local run and a
// server run of one scene give the same datasets; `demo` runs the built-in settling sphere bed
// the same way;
// `submit | status | list | watch | cancel | fetch` talk to graindemd (client/service_commands.h).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "client/report_command.h"
#include "client/service_commands.h"
#include "client/templates_command.h"
#include "engine/scenes/sphere_bed.h"
#include "server/jobs/scene_from_proto.h"
#include "server/jobs/scene_job_runner.h"

namespace {

int ExitCodeFor(const graindem::Status& s) {
  using graindem::StatusCode;
  switch (s.code()) {
    case StatusCode::kInvalidArgument: return 2;
    case StatusCode::kNotFound: return 3;
    case StatusCode::kFailedPrecondition: return 4;  // e.g. numerical blow-up
    case StatusCode::kCancelled: return 5;
    default: return 1;
  }
}

void PrintSummary(const char* what, const graindem::RunSummary& s, const std::string& out) {
  std::printf(
      "%s: %d bodies, %d walls, %lld steps of %.3g s (%.3f of the Rayleigh time %.3g s), "
      "t = %.4g s, kinetic energy %.3e J -> %.3e J, %.2f s wall (%.3g sphere-steps/s, kernel "
      "%s)%s%s\n",
      what, s.bodies, s.walls, static_cast<long long>(s.steps), s.time_step, s.rayleigh_fraction,
      s.rayleigh_time, s.simulated_time, s.kinetic_energy_initial, s.kinetic_energy_final,
      s.wall_seconds, s.sphere_steps_per_second, s.kernel.c_str(), out.empty() ? "" : " -> ",
      out.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graindem: DEM simulation of granular sands with realistic particle shapes"};
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "engine threads (0 = all cores)")->check(CLI::NonNegativeNumber);

  CLI::App* run = app.add_subcommand("run", "run a scene (JSON, graindem.v1.Scene)");
  std::string scene_path, out_path;
  bool local = false;
  run->add_option("scene", scene_path, "scene JSON file")->required();
  run->add_option("-o,--output", out_path, "HDF5 result file")->required();
  run->add_flag("--local", local, "run in-process, without a server");

  CLI::App* demo = app.add_subcommand("demo", "run the built-in demo: a sphere bed settling under gravity");
  std::string demo_out = "demo.h5";
  graindem::SphereBedOptions bed;
  demo->add_option("-o,--output", demo_out, "HDF5 result file");
  demo->add_option("--spheres", bed.count, "number of spheres")->check(CLI::Range(1, 1000000));
  demo->add_option("--duration", bed.duration, "simulated time [s]")->check(CLI::PositiveNumber);
  graindem::client::TemplatesCommand templates(app);
  graindem::client::ServiceCommands service(app);
  graindem::client::ReportCommand report(app);
  graindem::client::XdmfCommand xdmf(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; any other bad flag is an invalid argument: exit 2, as the
    // service commands' table says (client/service_commands.h). CLI11 names the flag.
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (report.Selected()) return report.Run();
  if (xdmf.Selected()) return xdmf.Run();
  if (templates.Selected()) return templates.Run();
  if (service.Selected()) return service.Run();

  // `run --local` and `demo` go through the same job runner as graindemd.
  auto run_scene = [&](const char* what, const graindem::SceneDescription& scene,
                       const std::string& json, const std::string& output) {
    graindem::jobs::SceneJobOptions job;
    job.output_path = output;
    job.scene_json = json;
    job.threads = threads;
    auto result = graindem::jobs::RunSceneJob(scene, job);
    if (!result.ok()) {
      spdlog::error("{}", result.status().message());
      return ExitCodeFor(result.status());
    }
    PrintSummary(what, result->summary, output);
    return 0;
  };
  if (*run) {
    if (!local) {
      spdlog::error("run: add --local to run in-process, or use `graindem submit` for graindemd");
      return 2;
    }
    std::string json;
    auto scene = graindem::jobs::LoadSceneFile(scene_path, &json);
    if (!scene.ok()) {
      spdlog::error("{}", scene.status().message());
      return ExitCodeFor(scene.status());
    }
    return run_scene("run", scene.value(), json, out_path);
  }
  const std::string json =
      "{\"builtin\": \"sphere_bed\", \"spheres\": " + std::to_string(bed.count) + "}";
  return run_scene("demo (settling sphere bed)", graindem::MakeSphereBed(bed), json, demo_out);
}
