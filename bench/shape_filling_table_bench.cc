// Sphere fillings side by side: the optimised filling (the default) and the paper's
// Ferellec–McDowell filling, for 10, 20, 30, 50 and 100 spheres at most, on a set of real
// particles and on virtual sand made from them. For each: the mean member count, mean
// |volume deviation|, mean principal-moment deviation (quasi-Monte Carlo, independent of the
// generator), IoU with the grain, the largest surface distances both ways (× r_eq), the
// smallest member (× r_eq) and the build time per template on one core (process CPU time, which
// other work on a shared machine does not inflate, with the worst template; and wall time).
//   bench_shape_filling_table [FOLDER_OF_DAT_FILES] [--limit N] [--virtual N] [--counts 10,20,...]
//                             [--methods optimized,paper] [--voxels N] [--iterations N]
//                             [--protrusion P] [--no-check]
// A grid cross-check of the quasi-Monte Carlo deviations is printed for the first particle.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "engine/shape/clump.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/shape_template.h"
#include "engine/shape/virtual_sand.h"

namespace {

using namespace graindem;

std::vector<int> ParseList(const std::string& text) {
  std::vector<int> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) out.push_back(std::atoi(item.c_str()));
  return out;
}

int g_voxels = 0, g_iterations = -1;
double g_protrusion = -1;
bool g_check = true;

ShapeTemplateOptions Options(FillingMethod method, int spheres) {
  ShapeTemplateOptions o;
  o.method = method;
  o.optimized.max_spheres = spheres;
  if (g_voxels > 0) o.optimized.voxels_per_radius = g_voxels;
  if (g_iterations >= 0) o.optimized.iterations = g_iterations;
  if (g_protrusion >= 0) o.optimized.protrusion = g_protrusion;
  // The paper's filling with every vertex a possible start (p_max 1) and the cap: the most
  // spheres it can place under its d_min / r_min, largest share of the volume it can reach.
  o.filling = SphereFillingParameters{0.05, 0.10, 1.0, 1, FillingOrder::kRandom, spheres};
  return o;
}

void Row(const char* set, const std::vector<ShSurface>& surfaces, FillingMethod method,
         int spheres) {
  const ShapeTemplateOptions o = Options(method, spheres);
  double members = 0, dv = 0, dpmi = 0, iou = 0, g2c = 0, c2g = 0, rmin = 0, seconds = 0;
  double cpu_seconds = 0, worst_cpu = 0;
  int n = 0;
  for (size_t i = 0; i < surfaces.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "p%zu", i);
    const std::clock_t cpu_start = std::clock();
    auto t = BuildShapeTemplate(surfaces[i], name, set, o);
    const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    if (!t.ok()) {
      std::fprintf(stderr, "%s\n", t.status().message().c_str());
      continue;
    }
    ++n;
    members += static_cast<double>(t->spheres.size());
    dv += std::abs(t->accuracy.volume_deviation);
    dpmi += t->accuracy.mean_moment_deviation;
    iou += t->fidelity.iou;
    g2c += t->fidelity.grain_to_clump;
    c2g += t->fidelity.clump_to_grain;
    rmin += t->fidelity.smallest_radius;
    seconds += t->build_seconds;
    cpu_seconds += cpu;
    worst_cpu = std::max(worst_cpu, cpu);
  }
  if (n == 0) return;
  const double m = n;
  std::printf(
      "| %s | %s | %d | %.1f | %.2f | %.2f | %.3f | %.3f | %.3f | %.3f | %.2f (%.2f) | %.2f |\n",
      set, FillingMethodName(method), spheres, members / m, 100 * dv / m, 100 * dpmi / m, iou / m,
      g2c / m, c2g / m, rmin / m, cpu_seconds / m, worst_cpu, seconds / m);
  std::fflush(stdout);
}

// The clump's volume on a regular grid of ~2·10⁷ cells against the quasi-Monte Carlo estimate.
void GridCrossCheck(const ShSurface& surface) {
  auto t = BuildShapeTemplate(surface, "check", "check", Options(FillingMethod::kOptimized, 30));
  if (!t.ok()) return;
  Clump clump{t->spheres};
  const Aabb box = clump.BoundingBox();
  const int n = 280;
  const Vec3 cell = box.size() / n;
  double inside = 0;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        if (clump.Contains(box.lower + Vec3(i + 0.5, j + 0.5, k + 0.5).cwiseProduct(cell)))
          inside += 1;
      }
    }
  }
  const double grid_volume = inside * cell.prod();
  std::printf(
      "grid cross-check (first particle, 30 spheres, %d^3 cells): clump volume %.6e m^3 on the "
      "grid, "
      "%.6e ± %.1e m^3 by quasi-Monte Carlo (difference %.3f %% of the particle volume)\n",
      n, grid_volume, t->clump.estimate.volume, t->clump.volume_error,
      100 * (t->clump.estimate.volume - grid_volume) / t->particle.volume);
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::string folder = std::string(GRAINDEM_SOURCE_DIR) + "/data/nist-sand-sh/MA106A-1-fine";
  int limit = 0, virtual_count = 0;
  std::vector<int> counts = {10, 20, 30, 50, 100};
  std::vector<FillingMethod> methods = {FillingMethod::kOptimized, FillingMethod::kPaper};
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--limit" && a + 1 < argc) {
      limit = std::atoi(argv[++a]);
    } else if (arg == "--virtual" && a + 1 < argc) {
      virtual_count = std::atoi(argv[++a]);
    } else if (arg == "--voxels" && a + 1 < argc) {
      g_voxels = std::atoi(argv[++a]);
    } else if (arg == "--iterations" && a + 1 < argc) {
      g_iterations = std::atoi(argv[++a]);
    } else if (arg == "--protrusion" && a + 1 < argc) {
      g_protrusion = std::atof(argv[++a]);
    } else if (arg == "--no-check") {
      g_check = false;
    } else if (arg == "--counts" && a + 1 < argc) {
      counts = ParseList(argv[++a]);
    } else if (arg == "--methods" && a + 1 < argc) {
      methods.clear();
      std::stringstream s(argv[++a]);
      std::string item;
      while (std::getline(s, item, ',')) {
        auto m = ParseFillingMethod(item);
        if (!m.ok()) {
          std::fprintf(stderr, "%s\n", m.status().message().c_str());
          return 2;
        }
        methods.push_back(m.value());
      }
    } else {
      folder = arg;
    }
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.path().extension() == ".dat") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (limit > 0 && static_cast<int>(files.size()) > limit) files.resize(static_cast<size_t>(limit));
  std::vector<ShSurface> surfaces;
  for (const fs::path& f : files) {
    auto s = ReadNistShFile(f.string());
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.status().message().c_str());
      return 1;
    }
    surfaces.push_back(s.value());
  }
  std::vector<ShSurface> sand;
  if (virtual_count > 0) {
    VirtualSandOptions vo;
    vo.count = virtual_count;
    auto generated = GenerateVirtualSand(surfaces, vo);
    if (!generated.ok()) {
      std::fprintf(stderr, "%s\n", generated.status().message().c_str());
      return 1;
    }
    sand = generated->particles;
  }
  std::printf("%zu particles from %s; %zu virtual sand particles made from them\n", surfaces.size(),
              folder.c_str(), sand.size());
  std::printf(
      "| set | method | max spheres | spheres | mean abs dV %% | mean abs dPMI %% | IoU | "
      "grain->clump [r_eq] | "
      "clump->grain [r_eq] | smallest [r_eq] | CPU s/template (worst) | wall s/template |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int count : counts) {
    for (FillingMethod method : methods) {
      Row("real", surfaces, method, count);
      if (!sand.empty()) Row("virtual", sand, method, count);
    }
  }
  if (g_check && !surfaces.empty()) GridCrossCheck(surfaces.front());
  return 0;
}
