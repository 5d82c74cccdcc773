// graindem: command-line client. `run --local` runs a scene, or a laboratory job spec
// (specimen, shear test, campaign: graindem.v1.JobSpec JSON), in-process (no server) through the
// same spec mapping and job runners the server uses (server/jobs/job_from_spec.h,
// server/jobs/scene_job_runner.h, server/jobs/lab_job_runner.h) and the same built-in template
// library, so a local run and a server run of one job give the same datasets; `demo` runs the
// built-in settling sphere bed the same way;
// `submit | status | list | watch | cancel | fetch` talk to graindemd (client/service_commands.h).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "client/lab_submit.h"
#include "client/report_command.h"
#include "client/service_commands.h"
#include "client/templates_command.h"
#include "client/templates_service_commands.h"
#include "engine/io/durable_file.h"
#include "engine/scenes/sphere_bed.h"
#include "server/jobs/job_from_spec.h"
#include "server/jobs/lab_job_runner.h"
#include "server/jobs/progress_to_proto.h"
#include "server/jobs/result_to_proto.h"
#include "server/jobs/scene_from_proto.h"
#include "server/jobs/scene_job_runner.h"
#include "server/jobs/template_catalog.h"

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
  if (!s.time_step_rule.empty()) std::printf("  time step: %s\n", s.time_step_rule.c_str());
}

// `run --local` of a laboratory job spec, with the built-in templates and `libraries`.
int RunLabLocally(const graindem::v1::JobSpec& spec, const std::vector<std::string>& libraries,
                  int threads, const std::string& output) {
  using graindem::jobs::TemplateCatalog;
  std::vector<TemplateCatalog::LibraryFile> files;
  for (const std::string& f : graindem::jobs::LibraryFilesIn(graindem::jobs::DefaultBuiltinTemplatesDir())) {
    files.push_back({f, TemplateCatalog::Origin::kBuiltin});
  }
  for (const std::string& f : libraries) files.push_back({f, TemplateCatalog::Origin::kServerLibrary});
  std::vector<std::string> log;
  const TemplateCatalog catalog(files, &log);
  graindem::jobs::EngineJob job;
  if (graindem::Status s = graindem::jobs::EngineJobOfSpec(spec, &catalog, &job); !s.ok()) {
    spdlog::error("{}", s.message());
    return s.code() == graindem::StatusCode::kNotFound ? 3 : 2;
  }
  if (job.kind == graindem::v1::JOB_KIND_TEMPLATE) {
    spdlog::error("spec.template_build: template jobs run on graindemd (graindem templates create)");
    return 2;
  }
  if (!job.specimen_job_id.empty()) {
    spdlog::error("spec.shear_test.specimen_job: a local run has no job store; give the specimen "
                  "inline (spec.shear_test.specimen)");
    return 2;
  }
  graindem::jobs::LabJobOptions o;
  o.output_path = output;
  o.threads = threads;
  o.progress_interval_s = 2.0;
  o.progress = [](const graindem::World&, const graindem::jobs::LabJobProgress& p) {
    graindem::v1::Job j;
    graindem::jobs::ToProgressProto(p, j.mutable_progress());
    const std::string steps = graindem::client::LabStepsText(j.progress());
    std::fprintf(stderr, "%5.1f %%  %s%s%s  ETA %s\n", 100.0 * p.fraction,
                 graindem::client::LabProgressText(j).c_str(), steps.empty() ? "" : "  ",
                 steps.c_str(), graindem::client::DurationText(p.eta_s).c_str());
  };
  auto r = graindem::jobs::RunLabJob(job.lab, o);
  if (!r.ok()) {
    spdlog::error("{}", r.status().message());
    return ExitCodeFor(r.status());
  }
  graindem::v1::Job done;
  done.set_kind(job.kind);
  graindem::jobs::ToResultProto(r.value(), done.mutable_result());
  std::printf("%s: %s; %lld steps, %.4g s simulated, %.1f s wall -> %s\n",
              graindem::v1::JobKind_Name(job.kind).c_str(),
              graindem::client::LabResultText(done).c_str(), static_cast<long long>(r->steps),
              r->simulated_time_s, r->wall_seconds, output.c_str());
  if (!r->time_step_rule.empty()) std::printf("  time step: %s\n", r->time_step_rule.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graindem: DEM simulation of granular sands with realistic particle shapes"};
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "engine threads (0 = all cores)")->check(CLI::NonNegativeNumber);

  CLI::App* run = app.add_subcommand(
      "run", "run a scene (graindem.v1.Scene JSON) or a laboratory job spec (graindem.v1.JobSpec JSON)");
  std::string scene_path, out_path;
  bool local = false;
  run->add_option("scene", scene_path, "scene or job spec JSON file")->required();
  run->add_option("-o,--output", out_path, "HDF5 result file")->required();
  run->add_flag("--local", local, "run in-process, without a server");
  std::vector<std::string> run_libraries;
  run->add_option("--templates", run_libraries,
                  "template library files for a laboratory job spec (besides the built-in one)")
      ->check(CLI::ExistingFile);

  CLI::App* demo = app.add_subcommand("demo", "run the built-in demo: a sphere bed settling under gravity");
  std::string demo_out = "demo.h5";
  graindem::SphereBedOptions bed;
  demo->add_option("-o,--output", demo_out, "HDF5 result file");
  demo->add_option("--spheres", bed.count, "number of spheres")->check(CLI::Range(1, 1000000));
  demo->add_option("--duration", bed.duration, "simulated time [s]")->check(CLI::PositiveNumber);
  graindem::client::TemplatesCommand templates(app);
  graindem::client::TemplateServiceCommands template_service(templates.subcommand());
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
  if (template_service.Selected()) return template_service.Run();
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
    if (auto text = graindem::ReadWholeFile(scene_path); text.ok()) {
      graindem::v1::JobSpec spec;
      if (graindem::client::ParseLabJobSpec(text.value(), &spec)) {
        return RunLabLocally(spec, run_libraries, threads, out_path);
      }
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
