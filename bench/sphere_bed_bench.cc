// The paper's sphere sample — 6500 spheres, diameters uniform in 1–2 mm, 2.6 g/cm³, in a
// 25 × 25 mm box, paper material (E = 5e7 Pa, ν = 0.15, e = 0.3, μ = 0.4), dt = 8e-7 s — run by
// graindem and by LIGGGHTS (Debian `liggghts`) from the identical state, side by side in one
// run. Reports sphere-steps per second and the ratio to the best LIGGGHTS configuration.
//
//   bench_sphere_bed [--spheres N] [--steps N] [--settle-steps N] [--work DIR]
//                    [--phase all|falling|settled] [--no-liggghts] [--threads N] [--skin M]
//                    [--isa both|scalar|avx2]
//
// graindem is timed on each contact-law path (engine/physics/contact_batch.h: the AVX2 batch
// and the scalar law, bitwise the same results) where the CPU has it; wall and CPU seconds.
//
// The settled state is cached in WORK/settled_<N>_<steps>.bin and reused by later runs.
// Two phases are timed: "falling" (the first steps from the loose lattice: few contacts) and
// "settled" (a bed prepared by settling under gravity: ~6 contacts per sphere, the state of a
// specimen). The settling preparation itself is not timed.
#include <omp.h>
#include <time.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/physics/contact_batch.h"
#include "engine/physics/time_step.h"
#include "engine/scenes/sphere_bed.h"
#include "tests/support/liggghts_driver.h"

namespace {

using graindem::SceneDescription;
using graindem::World;

struct Timing {
  std::string what;
  double sphere_steps_per_second = 0.0;
  double seconds = 0.0;
  double cpu_seconds = 0.0;  // all threads of the process
};

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Timing TimeGraindem(const SceneDescription& scene, long long steps, int threads, double skin,
                    bool scalar) {
  graindem::ForceScalarContacts(scalar);
  omp_set_num_threads(threads);
  SceneDescription s = scene;
  s.neighbor_skin = skin;
  auto world = graindem::BuildWorld(s);
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", world.status().message().c_str());
    std::exit(1);
  }
  world->UpdateNeighbors();
  world->ComputeForces();
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ProcessCpuSeconds();
  for (long long i = 0; i < steps; ++i) {
    if (!world->Step().ok()) std::exit(1);
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Timing t;
  t.cpu_seconds = ProcessCpuSeconds() - cpu0;
  // What the force pass walks per sphere: listed pairs (half list) and those touching.
  const double n = static_cast<double>(world->bodies().size());
  const auto records = world->Contacts();
  std::int64_t pair_contacts = 0;
  for (const auto& c : records) pair_contacts += c.j >= 0 ? 1 : 0;
  char pairs[128];
  std::snprintf(pairs, sizeof pairs, " [%.2f listed, %.2f touching pairs, %.2f wall contacts per sphere]",
                static_cast<double>(world->neighbors().pair_count()) / n,
                static_cast<double>(pair_contacts) / n,
                static_cast<double>(static_cast<std::int64_t>(records.size()) - pair_contacts) / n);
  t.what = std::string("graindem ") + graindem::ContactInstructionSet() + ", " +
           std::to_string(threads) + " thread(s), skin " +
           std::to_string(skin * 1e3).substr(0, 4) + " mm" + pairs;
  t.seconds = sec;
  t.sphere_steps_per_second = static_cast<double>(steps) * world->bodies().size() / sec;
  return t;
}

Timing TimeLiggghts(const SceneDescription& scene, long long steps, int ranks, double skin,
                    const std::string& dir) {
  graindem::liggghts::Options o;
  o.work_dir = dir;
  o.steps = steps;
  o.time_step = scene.time_step;
  o.neighbor_skin = skin;
  o.mpi_ranks = ranks;
  auto r = graindem::liggghts::Run(scene, o);
  Timing t;
  t.what = "LIGGGHTS, " + std::to_string(ranks) + " MPI rank(s), skin " +
           std::to_string(skin * 1e3).substr(0, 4) + " mm";
  if (!r.ok()) {
    std::fprintf(stderr, "%s\n", r.status().message().c_str());
    return t;
  }
  t.seconds = r->loop_seconds;
  t.sphere_steps_per_second = static_cast<double>(steps) * static_cast<double>(scene.spheres.size()) / r->loop_seconds;
  return t;
}

void Report(const char* phase, const std::vector<Timing>& ours, const std::vector<Timing>& theirs) {
  double best_ours = 0.0, best_theirs = 0.0;
  std::printf("\n== %s ==\n", phase);
  for (const Timing& t : ours) {
    std::printf("  %-44s %10.3e sphere-steps/s  (%.2f s, %.2f CPU s)\n", t.what.c_str(),
                t.sphere_steps_per_second, t.seconds, t.cpu_seconds);
    best_ours = std::max(best_ours, t.sphere_steps_per_second);
  }
  for (const Timing& t : theirs) {
    std::printf("  %-44s %10.3e sphere-steps/s  (%.2f s loop time)\n", t.what.c_str(), t.sphere_steps_per_second, t.seconds);
    best_theirs = std::max(best_theirs, t.sphere_steps_per_second);
  }
  if (best_theirs > 0.0) {
    std::printf("  best graindem / best LIGGGHTS = %.2f\n", best_ours / best_theirs);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int spheres = 6500;
  long long steps = 5000, settle_steps = 80000;
  std::string work = "bench_sphere_bed_work";
  std::string only_phase = "all";
  bool no_liggghts = false;
  int only_threads = 0;
  double only_skin = 0.0;
  std::string isa = "both";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-liggghts")) no_liggghts = true;
  }
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--phase")) only_phase = argv[i + 1];
    else if (!std::strcmp(argv[i], "--threads")) only_threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--skin")) only_skin = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--spheres")) spheres = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--steps")) steps = std::atoll(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--settle-steps")) settle_steps = std::atoll(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--work")) work = argv[i + 1];
    else if (!std::strcmp(argv[i], "--isa")) isa = argv[i + 1];
  }
  std::vector<bool> paths;  // force scalar?
  const bool has_avx2 = std::strcmp(graindem::ContactInstructionSet(), "avx2") == 0;
  if (isa != "scalar" && has_avx2) paths.push_back(false);
  if (isa != "avx2" || !has_avx2) paths.push_back(true);
  graindem::SphereBedOptions o;
  o.count = spheres;
  o.box_x = 25e-3;
  o.box_y = 25e-3;
  o.time_step = 8e-7;
  SceneDescription scene = graindem::MakeSphereBed(o);
  const bool have_liggghts = !no_liggghts && graindem::liggghts::Available();
  std::filesystem::create_directories(work);
  const int cores = omp_get_num_procs();
  const std::vector<double> skins =
      only_skin > 0.0 ? std::vector<double>{only_skin} : std::vector<double>{0.1e-3, 0.25e-3, 0.5e-3};
  std::printf("paper sphere sample: %d spheres, d = 1-2 mm, 25 x 25 mm box, dt = 8e-7 s, %lld timed steps, %d cores\n",
              spheres, steps, cores);

  auto run_phase = [&](const char* phase, const SceneDescription& s, const std::string& dir) {
    std::vector<Timing> ours, theirs;
    const int t_lo = only_threads > 0 ? only_threads : 1, t_hi = only_threads > 0 ? only_threads : cores;
    for (int threads = t_lo; threads <= t_hi; ++threads) {
      for (double skin : skins) {
        for (bool scalar : paths) ours.push_back(TimeGraindem(s, steps, threads, skin, scalar));
      }
    }
    if (have_liggghts) {
      for (int ranks = t_lo; ranks <= t_hi; ++ranks) {
        for (double skin : skins) {
          theirs.push_back(TimeLiggghts(s, steps, ranks, skin, work + "/" + dir + "_np" + std::to_string(ranks) + "_skin" + std::to_string(static_cast<int>(skin * 1e6))));
        }
      }
    } else {
      std::printf("  (liggghts not installed: no comparison)\n");
    }
    Report(phase, ours, theirs);
  };

  if (only_phase == "all" || only_phase == "falling") run_phase("falling from the lattice", scene, "falling");
  if (only_phase == "falling") return 0;

  // Prepare the settled bed: settle at 0.25 t_R (accuracy is irrelevant here).
  const std::string cache = work + "/settled_" + std::to_string(spheres) + "_" + std::to_string(settle_steps) + ".bin";
  const auto state_bytes = sizeof(graindem::Vec3) * 3 * static_cast<size_t>(spheres);
  std::vector<graindem::Vec3> state(3 * static_cast<size_t>(spheres));
  if (std::ifstream in(cache, std::ios::binary); in && in.read(reinterpret_cast<char*>(state.data()), static_cast<std::streamsize>(state_bytes))) {
    std::printf("\nsettled bed read from %s\n", cache.c_str());
  } else {
    SceneDescription prep = scene;
    auto dt = graindem::ChooseTimeStep(prep);
    prep.time_step = 0.25 * dt->rayleigh_time;
    omp_set_num_threads(only_threads > 0 ? only_threads : cores);
    auto world = graindem::BuildWorld(prep);
    const auto t0 = std::chrono::steady_clock::now();
    for (long long i = 0; i < settle_steps; ++i) {
      if (!world->Step().ok()) return 1;
    }
    std::size_t contacts = 0;
    for (const auto& c : world->Contacts()) contacts += c.overlap > 0.0;
    std::printf("\nsettled the bed: %lld steps of %.3g s in %.1f s; %.2f contacts per sphere, kinetic energy %.3e J\n",
                settle_steps, prep.time_step,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                static_cast<double>(contacts) / spheres, world->TranslationalKineticEnergy());
    for (int b = 0; b < spheres; ++b) {
      state[3 * b] = world->bodies().position[b];
      state[3 * b + 1] = world->bodies().velocity[b];
      state[3 * b + 2] = world->bodies().angular_velocity[b];
    }
    std::ofstream(cache, std::ios::binary).write(reinterpret_cast<const char*>(state.data()), static_cast<std::streamsize>(state_bytes));
  }
  for (int b = 0; b < spheres; ++b) {
    scene.spheres[b].position = state[3 * b];
    scene.spheres[b].velocity = state[3 * b + 1];
    scene.spheres[b].angular_velocity = state[3 * b + 2];
  }
  run_phase("settled bed", scene, "settled");
  return 0;
}
