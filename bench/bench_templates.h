// Clump templates for the clump benchmarks (bench_clump_cost_ratio, bench_multisphere): a
// template library file as it is, or the NIST SH files (*.dat) of a folder filled on the spot;
// and a library file's shape source for the benches that insert specimens
// (bench_direct_shear_campaign, bench_body_order).
#pragma once

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/template_library.h"
#include "engine/scenes/template_shape_source.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/shape_template.h"

namespace graindem::bench {

// `path` a library file: its templates. A folder: its *.dat files in name order, at most `limit`
// of them (0: all), filled with the paper's method (`paper`) or the optimised one, capped at
// `max_spheres` members (0: the paper's filling uncapped, the optimised one at 30).
inline StatusOr<std::vector<ShapeTemplate>> LoadBenchTemplates(const std::string& path, bool paper,
                                                               int max_spheres, size_t limit = 0) {
  if (!std::filesystem::is_directory(path)) return ReadTemplateLibrary(path);
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(path)) {
    if (e.path().extension() == ".dat") files.push_back(e.path().string());
  }
  if (files.empty()) return NotFound(path + ": no .dat files");
  std::sort(files.begin(), files.end());
  if (limit > 0 && files.size() > limit) files.resize(limit);
  ShapeTemplateOptions options;
  if (paper) {
    options.method = FillingMethod::kPaper;
    options.filling.max_spheres = max_spheres;
  } else {
    options.optimized.max_spheres = max_spheres > 0 ? max_spheres : 30;
  }
  std::vector<ShapeTemplate> out;
  for (const std::string& f : files) {
    StatusOr<ShSurface> surface = ReadNistShFile(f);
    if (!surface.ok()) return surface.status();
    StatusOr<ShapeTemplate> t =
        BuildShapeTemplate(*surface, std::filesystem::path(f).stem().string(), f, options);
    if (!t.ok()) return t.status();
    out.push_back(std::move(*t));
  }
  return out;
}

struct BenchTemplates {
  std::vector<ShapeTemplate> library;
  std::shared_ptr<const TemplateShapeSource> source;
};

// Reads the library file at `path` and makes its shape source; prints the error and exits on
// failure.
inline BenchTemplates LoadTemplatesOrExit(const std::string& path) {
  auto lib = ReadTemplateLibrary(path);
  if (!lib.ok()) {
    std::fprintf(stderr, "error: %s\n", lib.status().message().c_str());
    std::exit(1);
  }
  std::vector<TemplateShape> shapes;
  for (const ShapeTemplate& t : lib.value()) shapes.push_back(ToTemplateShape(t));
  auto source = TemplateShapeSource::Create(shapes, path);
  if (!source.ok()) {
    std::fprintf(stderr, "error: %s\n", source.status().message().c_str());
    std::exit(1);
  }
  return {std::move(lib.value()),
          std::make_shared<const TemplateShapeSource>(std::move(source.value()))};
}

}  // namespace graindem::bench
