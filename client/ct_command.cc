#include "client/ct_command.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "engine/io/template_library.h"
#include "engine/shape/sphere_filling.h"

namespace graindem::client {
namespace {

namespace fs = std::filesystem;

int ExitCode(const Status& s) {
  switch (s.code()) {
    case StatusCode::kNotFound:
      return 3;
    case StatusCode::kInvalidArgument:
    case StatusCode::kDataLoss:
    case StatusCode::kFailedPrecondition:
    case StatusCode::kOutOfRange:
      return 2;
    default:
      return 1;
  }
}

// A progress bar on a terminal; one line per stage (and per tenth of the particles) otherwise.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), bar_(enabled && isatty(fileno(stderr))) {}
  void operator()(const std::string& stage, double fraction) {
    if (!enabled_) return;
    const int percent = static_cast<int>(std::lround(100.0 * fraction));
    if (bar_) {
      const int width = 30, filled = percent * width / 100;
      std::fprintf(stderr, "\r[%s%s] %3d%% %-24s", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - filled), '.').c_str(), percent, stage.c_str());
      if (fraction >= 1.0) std::fprintf(stderr, "\n");
    } else if (stage != last_stage_ || percent / 10 != last_percent_ / 10) {
      std::fprintf(stderr, "[%3d%%] %s\n", percent, stage.c_str());
    }
    std::fflush(stderr);
    last_stage_ = stage;
    last_percent_ = percent;
  }

 private:
  bool enabled_, bar_;
  std::string last_stage_;
  int last_percent_ = -100;
};

}  // namespace

int RunFromCt(CtCommandOptions o, std::FILE* out) {
  if (o.output.empty()) {
    spdlog::error("templates from-ct: an output library (-o) is required");
    return 2;
  }
  if (o.threshold == "otsu") {
    o.pipeline.otsu = true;
  } else {
    char* end = nullptr;
    const long level = std::strtol(o.threshold.c_str(), &end, 10);
    if (end == o.threshold.c_str() || *end != '\0' || level < 0 || level > 65535) {
      spdlog::error("templates from-ct: --threshold must be `otsu` or a grey value in [0, 65535], got `{}`",
                    o.threshold);
      return 2;
    }
    o.pipeline.otsu = false;
    o.pipeline.threshold_level = static_cast<std::uint16_t>(level);
  }
  if (o.format == "tiff") o.read.format = imaging::VolumeFormat::kTiff;
  if (o.format == "raw") o.read.format = imaging::VolumeFormat::kRaw;
  if (o.format == "hdf5") o.read.format = imaging::VolumeFormat::kHdf5;
  if (o.pipeline.scan_name.empty()) o.pipeline.scan_name = fs::path(o.input).filename().string();
  if (o.pipeline.name_prefix.empty()) o.pipeline.name_prefix = fs::path(o.input).stem().string();
  if (Status s = imaging::ValidateCtPipelineOptions(o.pipeline); !s.ok()) {
    spdlog::error("templates from-ct: {}", s.message());
    return 2;
  }
  auto scan = imaging::ReadVolume(o.input, o.read);
  if (!scan.ok()) {
    spdlog::error("templates from-ct: {}", scan.status().message());
    return ExitCode(scan.status());
  }
  const imaging::Grid& g = scan->grey.grid;
  std::fprintf(out, "scan: %s, voxel %.4g µm, %.3g x %.3g x %.3g mm\n", scan->description.c_str(),
               g.voxel_size_m * 1e6, 1e3 * static_cast<double>(g.nx) * g.voxel_size_m,
               1e3 * static_cast<double>(g.ny) * g.voxel_size_m, 1e3 * static_cast<double>(g.nz) * g.voxel_size_m);
  Progress progress(o.progress);
  auto result = imaging::ExtractTemplates(scan->grey, o.pipeline, [&](const std::string& s, double f) { progress(s, f); });
  if (!result.ok()) {
    if (o.progress) std::fprintf(stderr, "\n");
    spdlog::error("templates from-ct: {}", result.status().message());
    return ExitCode(result.status());
  }
  const imaging::CtReport& r = result->report;
  const double voxel_volume = g.voxel_size_m * g.voxel_size_m * g.voxel_size_m;
  std::fprintf(out, "threshold: %s, grey level %u; solid %.2f%% of the volume, %lld cavity voxels filled\n",
               o.pipeline.otsu ? "Otsu" : "given", static_cast<unsigned>(r.threshold_level),
               100.0 * static_cast<double>(r.solid_voxels) / static_cast<double>(g.size()),
               static_cast<long long>(r.cavity_voxels_filled));
  std::fprintf(out, "particles found: %d (%s)\n", r.found,
               o.pipeline.split_touching ? ("watershed, h-maxima h = " + std::to_string(o.pipeline.h_maxima_voxels) +
                                            " voxels").c_str()
                                         : "connected components, no splitting");
  std::fprintf(out, "discarded: %d touching the volume border, %d below %lld voxels (%.4g mm³), %d failed the SH fit\n",
               r.discarded_border, r.discarded_small, static_cast<long long>(o.pipeline.min_particle_voxels),
               static_cast<double>(o.pipeline.min_particle_voxels) * voxel_volume * 1e9, r.discarded_fit);
  std::fprintf(out, "%-16s %9s %11s %9s %12s %12s %8s\n", "particle", "voxels", "volume_mm3", "d_eq_mm",
               "fit_rms_um", "points", "spheres");
  std::size_t t = 0;
  for (const imaging::CtParticle& p : r.particles) {
    if (!p.discarded_because.empty()) {
      std::fprintf(out, "%-16s %9lld %11.4f  discarded: %s\n", ("label " + std::to_string(p.label)).c_str(),
                   static_cast<long long>(p.voxels), p.voxel_volume_m3 * 1e9, p.discarded_because.c_str());
      continue;
    }
    const std::size_t spheres = t < result->templates.size() ? result->templates[t].spheres.size() : 0;
    ++t;
    std::fprintf(out, "%-16s %9lld %11.4f %9.3f %12.2f %12d %8zu\n", p.template_name.c_str(),
                 static_cast<long long>(p.voxels), p.voxel_volume_m3 * 1e9,
                 1e3 * std::cbrt(6.0 * p.voxel_volume_m3 / 3.14159265358979323846), p.fit_rms_m * 1e6,
                 p.surface_points, spheres);
  }
  std::fprintf(out, "stage times:");
  for (const imaging::CtStageTime& s : r.stages) std::fprintf(out, " %s %.2f s;", s.stage.c_str(), s.seconds);
  std::fprintf(out, "\n");
  const std::string tmp = o.output + ".tmp";
  if (Status s = WriteTemplateLibrary(tmp, result->templates); !s.ok()) {
    std::error_code ec;
    fs::remove(tmp, ec);
    spdlog::error("templates from-ct: {}", s.message());
    return 1;
  }
  std::error_code ec;
  fs::rename(tmp, o.output, ec);
  if (ec) {
    spdlog::error("templates from-ct: cannot rename {} to {}: {}", tmp, o.output, ec.message());
    return 1;
  }
  std::fprintf(out, "wrote %zu templates to %s\n", result->templates.size(), o.output.c_str());
  return 0;
}

CtCommand::CtCommand(CLI::App& templates) {
  app_ = templates.add_subcommand("from-ct", "µCT volume -> separated particles -> SH templates -> library (HDF5)");
  CtCommandOptions& o = options_;
  o.pipeline.name_prefix.clear();  // default: the scan's file name
  imaging::CtPipelineOptions& p = o.pipeline;
  app_->add_option("scan", o.input, "multi-page TIFF, folder of numbered TIFF slices, raw header (.hdr) or HDF5 (.h5)")
      ->required();
  app_->add_option("-o,--output", o.output, "template library to write (HDF5)")->required();
  app_->add_option("--voxel-size", o.read.voxel_size_m,
                   "voxel edge in metres (required for TIFF; raw headers and HDF5 may carry it)")
      ->check(CLI::PositiveNumber);
  app_->add_option("--threshold", o.threshold, "`otsu` or a grey value: solid where value >= it")->capture_default_str();
  app_->add_option("--median-radius", p.median_radius_voxels, "median filter radius in voxels (box), 0 = none")
      ->check(CLI::Range(0, 5))->capture_default_str();
  app_->add_option("--h-maxima", p.h_maxima_voxels,
                   "smallest dynamic of a distance maximum that starts its own particle, in voxels")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app_->add_option("--min-voxels", p.min_particle_voxels, "discard particles of fewer voxels")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app_->add_flag("!--keep-border", p.remove_border_particles, "keep particles that touch the volume border");
  app_->add_flag("!--no-split", p.split_touching, "no watershed: connected components are particles");
  app_->add_flag("!--keep-cavities", p.fill_cavities, "do not fill pores enclosed in a grain");
  app_->add_option("--max-voxels", o.read.max_voxels, "refuse volumes of more voxels (about 12 bytes each)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app_->add_option("--dataset", o.read.hdf5_dataset, "dataset path in an HDF5 input")->capture_default_str();
  app_->add_option("--format", o.format, "input format")
      ->check(CLI::IsMember({"auto", "tiff", "raw", "hdf5"}))->capture_default_str();
  app_->add_option("--degree", p.sh_degree, "spherical-harmonic degree of the fits")
      ->check(CLI::Range(0, 30))->capture_default_str();
  app_->add_option("--max-points", p.max_surface_points, "surface points per fit (evenly subsampled)")
      ->check(CLI::Range(100, 1000000))->capture_default_str();
  app_->add_option("--name", p.name_prefix, "template name prefix (default: the scan's file name)");
  filling_.Register(app_);
  app_->add_option("--level", p.shape.mesh_level, "icosphere level of the surface mesh")
      ->check(CLI::Range(1, 6))->capture_default_str();
  app_->add_flag("!--no-progress", o.progress, "no progress output");
}

bool CtCommand::Selected() const { return app_->parsed(); }

int CtCommand::Run() const {
  CtCommandOptions o = options_;
  if (Status s = filling_.Apply(&o.pipeline.shape); !s.ok()) {
    spdlog::error("templates from-ct: {}", s.message());
    return 2;
  }
  return RunFromCt(o, stdout);
}

}  // namespace graindem::client
