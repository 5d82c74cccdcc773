// Neighbour skin and rebuild policy: run time only, results must not change
// (docs/performance.md, "Run time against error").
//
// The Verlet list holds pairs closer than the skin and is rebuilt when a sphere has moved more
// than skin/2 (engine/physics/neighbor_list.h). A larger skin means fewer rebuilds and more
// listed pairs tested every step. The force on each sphere is summed over its touching pairs in
// partner order whatever the list holds, so every skin must give bitwise the same trajectory:
// the benchmark checks that (and exits non-zero if not) while timing each skin side by side.
// Two scenes: a dense gas (many rebuilds) and a bed settling under gravity (few).
//   bench_accuracy_neighbor_skin [--repeats R]
#include <omp.h>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tests/stability/stability_scenes.h"

namespace {

using namespace graindem;             // NOLINT
using namespace graindem::stability;  // NOLINT

// CPU time of this thread [s] (one thread; steadier than wall time on a shared machine).
double CpuNow() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Result {
  double seconds = 0.0;
  std::int64_t rebuilds = 0;
  double pairs_per_sphere = 0.0;
  std::vector<Vec3> state;
};

Result Run(const BoxOptions& o, double skin_over_rmin, int steps) {
  World base = BoxOfSpheres(o);
  WorldSettings s = base.settings();
  double r_min = 1.0;
  for (double r : base.members().radius) r_min = std::min(r_min, r);
  s.neighbor_skin = skin_over_rmin * r_min;
  World world(base.materials(), base.bodies(), base.members(), base.walls(), s);
  Result out;
  const double start = CpuNow();
  double pairs = 0.0;
  for (int i = 0; i < steps; ++i) {
    if (Status st = world.Step(); !st.ok()) {
      std::fprintf(stderr, "%s\n", st.message().c_str());
      std::exit(1);
    }
    if (i % 100 == 0) pairs += world.neighbors().pair_count();
  }
  out.seconds = CpuNow() - start;
  out.rebuilds = world.neighbors().rebuild_count();
  out.pairs_per_sphere = pairs / (steps / 100) / world.members().size();
  out.state = world.bodies().position;
  out.state.insert(out.state.end(), world.bodies().velocity.begin(), world.bodies().velocity.end());
  out.state.insert(out.state.end(), world.bodies().angular_velocity.begin(),
                   world.bodies().angular_velocity.end());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  for (int a = 1; a + 1 < argc; ++a) {
    if (std::string(argv[a]) == "--repeats") repeats = std::atoi(argv[++a]);
  }
  omp_set_num_threads(1);
  const std::vector<double> skins = {0.05, 0.1, 0.25, 0.5, 1.0, 2.0};
  struct Scene {
    const char* name;
    BoxOptions options;
    int steps;
  };
  BoxOptions gas;
  gas.material = Paper(0.9, 0.4);
  gas.per_side = 10;
  gas.spacing = 2.3e-3;
  gas.speed = 1.0;
  gas.radius_ratio = 1.5;
  BoxOptions bed = gas;
  bed.material = Paper(0.3, 0.4);
  bed.speed = 0.05;
  bed.spacing = 2.02e-3;
  bed.gravity = Vec3(0, 0, -9.81);
  const std::vector<Scene> scenes = {{"gas, 1 m/s", gas, 4000}, {"bed settling", bed, 20000}};
  bool all_equal = true;
  for (const Scene& sc : scenes) {
    std::printf("\n## %s (1000 spheres, radii 0.67-1 mm, %d steps of 0.1 t_R, one thread; "
                "median of %d)\n\n| skin / r_min | CPU time [s] | time / time(0.5) | rebuilds | "
                "listed pairs / sphere | state equal to skin 0.5 |\n|---|---|---|---|---|---|\n",
                sc.name, sc.steps, repeats);
    std::vector<Result> results(skins.size());
    std::vector<std::vector<double>> times(skins.size());
    for (int r = 0; r < repeats; ++r) {
      for (size_t k = 0; k < skins.size(); ++k) {
        results[k] = Run(sc.options, skins[k], sc.steps);
        times[k].push_back(results[k].seconds);
      }
    }
    const size_t ref = 3;  // skin 0.5 r_min, the default
    std::vector<double> median(skins.size());
    for (size_t k = 0; k < skins.size(); ++k) {
      std::sort(times[k].begin(), times[k].end());
      median[k] = times[k][times[k].size() / 2];
    }
    for (size_t k = 0; k < skins.size(); ++k) {
      const bool equal = results[k].state.size() == results[ref].state.size() &&
                         std::memcmp(results[k].state.data(), results[ref].state.data(),
                                     results[k].state.size() * sizeof(Vec3)) == 0;
      all_equal = all_equal && equal;
      std::printf("| %.2f | %.3f | %.2f | %lld | %.1f | %s |\n", skins[k], median[k],
                  median[k] / median[ref], static_cast<long long>(results[k].rebuilds),
                  results[k].pairs_per_sphere, equal ? "bitwise" : "DIFFERENT");
    }
  }
  if (!all_equal) {
    std::printf("\nFAILED: some skin changed the results\n");
    return 1;
  }
  return 0;
}
