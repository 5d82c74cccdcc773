// Scaling (docs/performance.md, "Scaling"): cost per sphere-step and memory per sphere from 1e3
// to 1e6 spheres, and strong scaling from 1 to 2 threads; the same for clumps.
//
// The scene is the same at every size: a jittered cubic lattice of 1 mm paper-material spheres
// (or 3-member rod clumps) 1 % closer than touching in a closed box, with random velocities
// (0.1 m/s rms), e = 0.3, μ = 0.4, no gravity, 0.1 t_R; so the contacts per sphere (~3 pairs)
// and the neighbour rebuild rate do not depend on the size and the cost per sphere-step should
// be flat. Every size is a full cube of side round(∛bodies) (a partly filled lattice would leave
// a gap the lattice relaxes into), and every timing runs the same --steps from the same start
// (small worlds are rebuilt and run again until --steps-budget sphere-steps are timed), so the
// scene's state is the same at every size. Memory: bytes allocated (glibc mallinfo2, including mmap'd blocks) by the world
// after its first steps, divided by the member spheres. Each timing is the median of
// --repeats runs (default 3); the thread counts alternate within each repeat, so 1 and 2
// threads are measured side by side.
// The one-thread cost is also given as the thread's CPU time, which a machine shared with
// other work does not inflate; the load average at the start is printed.
//   bench_scaling [--min-spheres N] [--max-spheres N] [--kinds spheres|rods|both] [--repeats R] [--steps S] [--steps-budget SPHERE_STEPS]
#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "tests/stability/stability_scenes.h"

namespace {

using namespace graindem;             // NOLINT
using namespace graindem::stability;  // NOLINT

struct Scene {
  Bodies bodies;
  MemberSpheres members;
  std::vector<Wall> walls;
  WorldSettings settings;
};

// side³ bodies on a cubic lattice; clumps: rods of 3 members (pitch r) along x.
Scene Lattice(int side, bool clumps) {
  const double r = 1e-3;
  // Spheres 1.98 r apart; rods (length 4 r) aligned with x, 3.96 r apart along x and 1.98 r
  // across: every member overlaps its lattice neighbours by 1 % of r.
  const Vec3 spacing = clumps ? Vec3(3.96 * r, 1.98 * r, 1.98 * r) : Vec3::Constant(1.98 * r);
  const RodShape rod = Rod(3, r, r);
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0.0, 0.1 / std::sqrt(3.0));
  std::uniform_real_distribution<double> jitter(-0.005 * r, 0.005 * r);
  Scene s;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      for (int k = 0; k < side; ++k) {
        const Vec3 x = (Vec3(i, j, k) + Vec3::Constant(0.5)).cwiseProduct(spacing) +
                       Vec3(jitter(rng), jitter(rng), jitter(rng));
        const Vec3 v(n01(rng), n01(rng), n01(rng));
        if (clumps) {
          AddClumpBody(s.bodies, s.members, x, v, Vec3::Zero(), Quat::Identity(), rod.mass,
                       rod.volume, rod.inertia, rod.offsets, rod.radii, 0);
        } else {
          AddSphereBody(s.bodies, s.members, x, v, Vec3::Zero(), r, kDensity, 0);
        }
      }
    }
  }
  const Vec3 size = side * spacing;
  s.walls = {Plane(Vec3::Zero(), Vec3::UnitX(), "x-"), Plane(Vec3(size.x(), 0, 0), -Vec3::UnitX(), "x+"),
             Plane(Vec3::Zero(), Vec3::UnitY(), "y-"), Plane(Vec3(0, size.y(), 0), -Vec3::UnitY(), "y+"),
             Plane(Vec3::Zero(), Vec3::UnitZ(), "z-"), Plane(Vec3(0, 0, size.z()), -Vec3::UnitZ(), "z+")};
  s.settings.time_step = 0.1 * RayleighTime(r, kDensity, 5e7, 0.15);
  s.settings.max_speed = 20.0;
  return s;
}

double CpuNow() {  // CPU time of the calling thread [s]
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Measure {
  double ns_per_sphere_step = 0.0;      // wall time
  double cpu_ns_per_sphere_step = 0.0;  // CPU time of the master thread (all work with 1 thread)
  double bytes_per_sphere = 0.0;
  double contacts_per_sphere = 0.0;
};

// Builds the world, runs 5 steps untimed, then times `steps` steps; again until `budget`
// sphere-steps are timed (the same steps from the same start each time).
Measure Run(const Scene& scene, int threads, std::int64_t steps, double budget) {
  omp_set_num_threads(threads);
  // In-use heap: small chunks (uordblks) plus large mmap'd blocks (hblkhd).
  auto in_use = [] {
    const struct mallinfo2 mi = mallinfo2();
    return mi.uordblks + mi.hblkhd;
  };
  Measure m;
  double seconds = 0.0, cpu_seconds = 0.0, sphere_steps = 0.0;
  while (sphere_steps == 0.0 || sphere_steps < budget) {
    const std::size_t before = in_use();
    World world(MaterialTable({Paper(0.3, 0.4)}), scene.bodies, scene.members, scene.walls,
                scene.settings);
    for (int s = 0; s < 5; ++s) {
      if (!world.Step().ok()) std::abort();
    }
    const double spheres = static_cast<double>(world.members().size());
    m.bytes_per_sphere = static_cast<double>(in_use() - before) / spheres;
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = CpuNow();
    for (std::int64_t s = 0; s < steps; ++s) {
      if (Status st = world.Step(); !st.ok()) {
        std::fprintf(stderr, "%s\n", st.message().c_str());
        std::abort();
      }
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cpu_seconds += CpuNow() - cpu_start;
    sphere_steps += spheres * static_cast<double>(steps);
    m.contacts_per_sphere = static_cast<double>(world.Contacts().size()) / spheres;
  }
  m.ns_per_sphere_step = 1e9 * seconds / sphere_steps;
  m.cpu_ns_per_sphere_step = 1e9 * cpu_seconds / sphere_steps;
  return m;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t min_spheres = 1000, max_spheres = 1000000;
  std::string kinds = "both";
  int repeats = 3;
  std::int64_t steps = 100;  // per world
  double budget = 3e7;       // sphere-steps per timing
  for (int a = 1; a + 1 < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--max-spheres") max_spheres = std::atoll(argv[++a]);
    else if (arg == "--min-spheres") min_spheres = std::atoll(argv[++a]);
    else if (arg == "--kinds") kinds = argv[++a];
    else if (arg == "--repeats") repeats = std::atoi(argv[++a]);
    else if (arg == "--steps") steps = std::atoll(argv[++a]);
    else if (arg == "--steps-budget") budget = std::atof(argv[++a]);
  }
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    double load = 0.0;
    if (std::fscanf(f, "%lf", &load) == 1) std::printf("load average at start: %.1f\n\n", load);
    std::fclose(f);
  }
  std::printf("| bodies | kind | member spheres | contacts / sphere | ns / sphere-step, 1 thread, "
              "CPU | 1 thread, wall | 2 threads, wall | speed-up 1→2 (wall) | bytes / sphere "
              "|\n|---|---|---|---|---|---|---|---|---|\n");
  for (int clumps = 0; clumps < 2; ++clumps) {
    if (kinds != "both" && (kinds == "rods") != (clumps == 1)) continue;
    for (std::int64_t n = min_spheres; n <= max_spheres; n *= 10) {
      const double bodies = clumps ? static_cast<double>(n) / 3.0 : static_cast<double>(n);
      const Scene scene = Lattice(static_cast<int>(std::lround(std::cbrt(bodies))), clumps != 0);
      const double spheres = static_cast<double>(scene.members.size());
      std::vector<double> one, two, cpu;
      Measure last;
      for (int r = 0; r < repeats; ++r) {
        last = Run(scene, 1, steps, budget);
        one.push_back(last.ns_per_sphere_step);
        cpu.push_back(last.cpu_ns_per_sphere_step);
        two.push_back(Run(scene, 2, steps, budget).ns_per_sphere_step);
      }
      const double t1 = Median(one), t2 = Median(two);
      std::printf("| %lld | %s | %.0f | %.2f | %.1f | %.1f | %.1f | %.2f | %.0f |\n",
                  static_cast<long long>(scene.bodies.size()), clumps ? "3-sphere rods" : "spheres",
                  spheres, last.contacts_per_sphere, Median(cpu), t1, t2, t1 / t2,
                  last.bytes_per_sphere);
      std::fflush(stdout);
    }
  }
  return 0;
}
