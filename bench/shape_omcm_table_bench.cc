// OMCM accuracy table on a set of real particles, in the form of the paper's Table 1: for each
// generation parameter set, the mean number of spheres per clump, the mean |volume deviation|,
// the mean |PMI deviation| (quasi-Monte Carlo, and the paper's Monte Carlo with N = 10 000)
// and the time per template.
//   bench_shape_omcm_table [FOLDER_OF_DAT_FILES] [MESH_LEVEL]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/shape/nist_sh_file.h"
#include "engine/shape/shape_template.h"

namespace {

struct Row {
  const char* label;
  graindem::SphereFillingParameters filling;
};

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const std::string folder = argc > 1 ? argv[1] : std::string(GRAINDEM_SOURCE_DIR) + "/data/nist-sand-sh/MA106A-1-fine";
  const int level = argc > 2 ? std::atoi(argv[2]) : 4;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.path().extension() == ".dat") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<graindem::ShSurface> surfaces;
  for (const fs::path& f : files) {
    auto s = graindem::ReadNistShFile(f.string());
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.status().message().c_str());
      return 1;
    }
    surfaces.push_back(s.value());
  }
  using graindem::FillingOrder;
  const Row rows[] = {
      {"random   set 1 (strict)", {0.20, 0.40, 0.05, 1, FillingOrder::kRandom, 0}},
      {"random   set 2", {0.10, 0.25, 0.20, 1, FillingOrder::kRandom, 0}},
      {"random   set 3 (permissive)", {0.03, 0.10, 0.60, 1, FillingOrder::kRandom, 0}},
      {"largest-first, <=30 spheres", {0.02, 0.10, 1.00, 1, FillingOrder::kLargestFirst, 30}},
      {"random, <=30 spheres", {0.05, 0.10, 1.00, 1, FillingOrder::kRandom, 30}},
      {"random, <=30, larger d_min", {0.10, 0.15, 1.00, 1, FillingOrder::kRandom, 30}},
  };
  std::printf("%zu particles from %s, icosphere level %d\n", surfaces.size(), folder.c_str(), level);
  std::printf("%-30s %5s %5s %5s %8s %9s %9s %9s %9s %9s\n", "parameter set", "d_min", "r_min",
              "p_max", "spheres", "|dV|%", "|dPMI|%", "|dV|%MC", "|dPMI|%MC", "s/templ");
  for (const Row& row : rows) {
    graindem::ShapeTemplateOptions o;
    o.mesh_level = level;
    o.method = graindem::FillingMethod::kPaper;
    o.filling = row.filling;
    double spheres = 0, dv = 0, dpmi = 0, dv_mc = 0, dpmi_mc = 0, seconds = 0;
    for (size_t i = 0; i < surfaces.size(); ++i) {
      auto t = graindem::BuildShapeTemplate(surfaces[i], files[i].stem().string(), files[i].string(), o);
      if (!t.ok()) {
        std::fprintf(stderr, "%s\n", t.status().message().c_str());
        return 1;
      }
      spheres += static_cast<double>(t->spheres.size());
      dv += std::abs(t->accuracy.volume_deviation);
      dpmi += t->accuracy.mean_moment_deviation;
      dv_mc += std::abs(t->accuracy_monte_carlo.volume_deviation);
      dpmi_mc += t->accuracy_monte_carlo.mean_moment_deviation;
      seconds += t->build_seconds;
    }
    const double n = static_cast<double>(surfaces.size());
    std::printf("%-30s %5.2f %5.2f %5.2f %8.1f %9.2f %9.2f %9.2f %9.2f %9.3f\n", row.label,
                row.filling.d_min, row.filling.r_min, row.filling.p_max, spheres / n, 100 * dv / n,
                100 * dpmi / n, 100 * dv_mc / n, 100 * dpmi_mc / n, seconds / n);
    std::fflush(stdout);
  }
  std::printf("paper's chosen set (Table 1, set 2): 30 spheres, 8.7%% volume, 10.1%% PMI deviation\n");
  return 0;
}
