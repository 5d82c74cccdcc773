#include "client/templates_command.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "engine/io/template_library.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/sh_fit.h"

namespace graindem::client {
namespace {

namespace fs = std::filesystem;

bool IsCoefficientFile(const fs::path& p) { return p.extension() == ".dat"; }
bool IsPointCloud(const fs::path& p) { return p.extension() == ".xyz"; }

StatusOr<std::vector<fs::path>> CollectInputs(const std::vector<std::string>& inputs) {
  std::vector<fs::path> files;
  for (const std::string& input : inputs) {
    const fs::path p(input);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::directory_iterator(p, ec)) {
        if (entry.is_regular_file() && (IsCoefficientFile(entry.path()) || IsPointCloud(entry.path()))) {
          found.push_back(entry.path());
        }
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) return InvalidArgument(input + ": no *.dat coefficient or *.xyz point files");
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      return NotFound(input + ": no such file or folder");
    }
  }
  return files;
}

StatusOr<ShSurface> LoadPointCloud(const fs::path& path, const TemplatesBuildOptions& o) {
  StatusOr<std::vector<Vec3>> points = ReadPointFile(path, o.metres_per_unit);
  if (!points.ok()) return points.status();
  ShFitOptions fit_options;
  fit_options.degree = o.sh_degree;
  auto fit = FitShSurface(points.value(), fit_options);
  if (!fit.ok()) return Status(fit.status().code(), path.string() + ": " + fit.status().message());
  return fit->surface;
}

// A figure that older libraries did not record prints as "-".
std::string Figure(bool known, double value) {
  if (!known) return "-";
  char b[32];
  std::snprintf(b, sizeof(b), "%.3f", value);
  return b;
}

void PrintTable(const std::vector<ShapeTemplate>& templates, std::FILE* out) {
  std::fprintf(out, "%-28s %-9s %7s %8s %9s %8s %9s %6s %7s %7s %7s %8s %7s %7s\n", "template", "method",
               "spheres", "dV_qmc%", "dPMI_qmc%", "dV_mc%", "dPMI_mc%", "IoU", "g->c", "c->g", "r_min",
               "d_eq_mm", "spher.", "time_s");
  double spheres = 0, dv = 0, dpmi = 0, dv_mc = 0, dpmi_mc = 0, seconds = 0, iou = 0, g2c = 0, c2g = 0;
  double smallest = 0;
  int measured = 0;
  for (const ShapeTemplate& t : templates) {
    const ClumpFidelity& f = t.fidelity;
    std::fprintf(out, "%-28s %-9s %7zu %8.2f %9.2f %8.2f %9.2f %6s %7s %7s %7.3f %8.3f %7.3f %7.3f\n", t.name.c_str(),
                 FillingMethodName(t.method), t.spheres.size(), 100 * t.accuracy.volume_deviation,
                 100 * t.accuracy.mean_moment_deviation, 100 * t.accuracy_monte_carlo.volume_deviation,
                 100 * t.accuracy_monte_carlo.mean_moment_deviation, Figure(f.measured, f.iou).c_str(),
                 Figure(f.measured, f.grain_to_clump).c_str(), Figure(f.measured, f.clump_to_grain).c_str(),
                 f.smallest_radius, 1e3 * t.descriptors.equivalent_diameter, t.descriptors.sphericity, t.build_seconds);
    spheres += static_cast<double>(t.spheres.size());
    dv += std::abs(t.accuracy.volume_deviation);
    dpmi += t.accuracy.mean_moment_deviation;
    dv_mc += std::abs(t.accuracy_monte_carlo.volume_deviation);
    dpmi_mc += t.accuracy_monte_carlo.mean_moment_deviation;
    seconds += t.build_seconds;
    smallest += f.smallest_radius;
    if (f.measured) {
      ++measured;
      iou += f.iou;
      g2c += f.grain_to_clump;
      c2g += f.clump_to_grain;
    }
  }
  if (templates.empty()) return;
  const double n = static_cast<double>(templates.size());
  const double m = std::max(1, measured);
  std::fprintf(out, "%-38s %7.1f %8.2f %9.2f %8.2f %9.2f %6s %7s %7s %7.3f %8s %7s %7.3f\n", "mean (|dV|, mean |dPMI|)",
               spheres / n, 100 * dv / n, 100 * dpmi / n, 100 * dv_mc / n, 100 * dpmi_mc / n,
               Figure(measured > 0, iou / m).c_str(), Figure(measured > 0, g2c / m).c_str(),
               Figure(measured > 0, c2g / m).c_str(), smallest / n, "", "", seconds / n);
  const ShapeTemplate& first = templates.front();
  std::string parameters;
  char b[256];
  if (first.method == FillingMethod::kPaper) {
    std::snprintf(b, sizeof(b), "paper's filling: d_min %.3g, r_min %.3g (x r_eq), p_max %.3g, order %s",
                  first.filling.d_min, first.filling.r_min, first.filling.p_max, FillingOrderName(first.filling.order));
  } else {
    const OptimizedFillingParameters& o = first.optimized;
    std::snprintf(b, sizeof(b), "optimized filling: at most %d spheres, r_min %.3g, protrusion %.3g (x r_eq)",
                  o.max_spheres, o.r_min, o.protrusion);
  }
  parameters = b;
  std::fprintf(out,
               "%zu templates, %s: %.1f spheres per clump, mean |volume deviation| %.2f%%, mean |PMI "
               "deviation| %.2f%% (quasi-Monte Carlo; paper's Monte Carlo: %.2f%%, %.2f%%), IoU %s, largest "
               "surface distance grain->clump %s and clump->grain %s (x r_eq), smallest member %.3f r_eq, "
               "%.3f s per template\n",
               templates.size(), parameters.c_str(), spheres / n, 100 * dv / n, 100 * dpmi / n, 100 * dv_mc / n,
               100 * dpmi_mc / n, Figure(measured > 0, iou / m).c_str(),
               Figure(measured > 0, g2c / m).c_str(), Figure(measured > 0, c2g / m).c_str(),
               smallest / n, seconds / n);
  std::fprintf(out,
               "columns: dV, dPMI: volume and mean principal-moment deviation [%%]; IoU: intersection over "
               "union with the grain; g->c, c->g: largest surface distance grain to clump and clump to "
               "grain [x r_eq]; r_min: smallest member [x r_eq]; time_s: build time [s]\n");
}

void ShowProgress(size_t done, size_t total, const std::string& name) {
  const int width = 30;
  const int filled = static_cast<int>(width * static_cast<double>(done) / static_cast<double>(total));
  std::fprintf(stderr, "\r[%s%s] %zu/%zu %-32s", std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(width - filled), '.').c_str(), done, total, name.c_str());
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace

// `x y z` per line (blank lines and `#` comments skipped), scaled to metres.
StatusOr<std::vector<Vec3>> ReadPointFile(const std::string& path, double metres_per_unit) {
  std::ifstream in(path);
  if (!in) return NotFound(path + ": cannot open the point file");
  std::vector<Vec3> points;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double x = 0, y = 0, z = 0;
    if (!(s >> x >> y >> z)) {
      return InvalidArgument(path + ":" + std::to_string(number) + ": expected `x y z`");
    }
    points.emplace_back(x * metres_per_unit, y * metres_per_unit, z * metres_per_unit);
  }
  return points;
}

int BuildTemplates(const TemplatesBuildOptions& options, std::FILE* out) {
  if (options.output.empty()) {
    spdlog::error("templates build: an output library (-o) is required");
    return 2;
  }
  const Status valid = options.shape.method == FillingMethod::kPaper
                           ? ValidateSphereFillingParameters(options.shape.filling)
                           : ValidateOptimizedFillingParameters(options.shape.optimized);
  if (Status s = valid; !s.ok()) {
    spdlog::error("templates build: {}", s.message());
    return 2;
  }
  auto files = CollectInputs(options.inputs);
  if (!files.ok()) {
    spdlog::error("templates build: {}", files.status().message());
    return files.status().code() == StatusCode::kNotFound ? 3 : 2;
  }
  std::vector<fs::path> inputs = files.value();
  if (options.limit > 0 && static_cast<int>(inputs.size()) > options.limit) {
    inputs.resize(static_cast<size_t>(options.limit));
  }
  const bool bar = options.progress && isatty(fileno(stderr));
  // The particles, each named after its file; an input that cannot be read is reported and
  // left out.
  std::vector<TemplateRecipe> recipes;
  std::vector<std::string> paths;
  int failed = 0;
  for (const fs::path& path : inputs) {
    StatusOr<ShSurface> surface = Status(StatusCode::kInternal, "unset");
    if (IsPointCloud(path)) {
      surface = LoadPointCloud(path, options);
    } else {
      NistShReadOptions read;
      read.degree = options.sh_degree;
      read.metres_per_unit = options.metres_per_unit;
      surface = ReadNistShFile(path.string(), read);
    }
    if (!surface.ok()) {
      spdlog::error("{}", surface.status().message());
      ++failed;
      continue;
    }
    recipes.push_back({std::move(surface.value()), path.stem().string(), path.string()});
    paths.push_back(path.string());
  }
  if (recipes.empty()) {
    spdlog::error("templates build: no template could be built");
    return 2;
  }
  // The same build as graindemd's template jobs (BuildTemplateLibrary); a particle that cannot
  // be filled is reported and left out.
  TemplateLibraryBuildOptions build;
  build.shape = options.shape;
  size_t skipped = 0;
  build.skip = [&](size_t k, const Status& error) {
    spdlog::error("{}: {}", paths[k], error.message());
    ++skipped;
  };
  if (bar) {
    ShowProgress(0, recipes.size(), recipes.front().name);
    build.progress = [&](size_t done, size_t total, const std::string&) {
      if (done < total) ShowProgress(done, total, recipes[done].name);
    };
  }
  StatusOr<TemplateLibraryBuild> written = BuildTemplateLibrary(recipes, options.output, build);
  failed += static_cast<int>(skipped);
  if (bar) ShowProgress(recipes.size(), recipes.size(), "");
  if (skipped == recipes.size()) {
    spdlog::error("templates build: no template could be built");
    return 2;
  }
  if (!written.ok()) {
    spdlog::error("{}", written.status().message());
    return 1;
  }
  const std::vector<ShapeTemplate>& templates = written->templates;
  PrintTable(templates, out);
  std::fprintf(out, "wrote %zu templates to %s%s\n", templates.size(), options.output.c_str(),
               failed ? (" (" + std::to_string(failed) + " inputs failed)").c_str() : "");
  return failed ? 1 : 0;
}

int ShowTemplateLibrary(const std::string& path, std::FILE* out) {
  auto templates = ReadTemplateLibrary(path);
  if (!templates.ok()) {
    spdlog::error("{}", templates.status().message());
    return templates.status().code() == StatusCode::kNotFound ? 3 : 2;
  }
  PrintTable(templates.value(), out);
  return 0;
}

TemplatesCommand::TemplatesCommand(CLI::App& app) {
  templates_ = app.add_subcommand(
      "templates",
      "shape templates: build or inspect a library file (build, show, from-ct), or the "
      "library of graindemd (list, get, create, delete)");
  templates_->require_subcommand(1);
  build_ = templates_->add_subcommand(
      "build", "SH particles (NIST *.dat or *.xyz point clouds) -> sphere clumps -> library (HDF5)");
  TemplatesBuildOptions& o = build_options_;
  build_->add_option("inputs", o.inputs, "coefficient/point files or folders of them")->required();
  build_->add_option("-o,--output", o.output, "template library to write (HDF5)")->required();
  filling_.Register(build_);
  build_->add_option("--level", o.shape.mesh_level, "icosphere level of the surface mesh")
      ->check(CLI::Range(1, 6))->capture_default_str();
  build_->add_option("--degree", o.sh_degree, "spherical-harmonic degree")
      ->check(CLI::Range(0, 30))->capture_default_str();
  build_->add_option("--length-unit", o.metres_per_unit, "metres per length unit of the inputs")
      ->check(CLI::PositiveNumber)->capture_default_str();
  build_->add_option("--samples", o.shape.clump_sampling.points_per_replica,
                     "quasi-Monte Carlo points per replica (16 replicas) for clump properties")
      ->check(CLI::Range(256, 1 << 24))->capture_default_str();
  build_->add_option("--limit", o.limit, "use at most this many input files")->check(CLI::NonNegativeNumber);
  build_->add_flag("!--no-progress", o.progress, "no progress bar");
  show_ = templates_->add_subcommand("show", "print the table of a template library");
  show_->add_option("library", show_path_, "template library (HDF5)")->required();
  from_ct_ = std::make_unique<CtCommand>(*templates_);

}

bool TemplatesCommand::Selected() const { return templates_->parsed(); }

int TemplatesCommand::Run() const {
  if (show_->parsed()) return ShowTemplateLibrary(show_path_, stdout);
  if (from_ct_->Selected()) return from_ct_->Run();
  TemplatesBuildOptions options = build_options_;
  if (Status s = filling_.Apply(&options.shape); !s.ok()) {
    spdlog::error("templates build: {}", s.message());
    return 2;
  }
  return BuildTemplates(options, stdout);
}

}  // namespace graindem::client
