// Cost of a clump member against a plain sphere: a bed of OMCM clumps from a template library
// (default 500 clumps of ≤ 30 members built from the bundled NIST sand) and a bed of plain
// spheres with the same number of member spheres and the same member radii, both settling
// under gravity in a 25 × 25 mm box (paper material), timed side by side in one run.
//
//   graindem templates build data/nist-sand-sh/MA106A-1-fine --max-spheres 30 -o lib.h5
//   bench_clump_bed lib.h5 [--clumps N] [--prep-steps N] [--steps N] [--threads N]
//
// Reports member-sphere-steps per second for both and their ratio (goal: a clump member costs
// at most 1.3× a plain sphere).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <random>
#include <string>

#include "engine/io/template_library.h"
#include "engine/scenes/scene.h"

namespace {

using namespace graindem;

struct Timing {
  double member_steps_per_second = 0.0;
  double contacts_per_member = 0.0;
  Index members = 0;
  Index rebuilds = 0;
  double skin = 0.0;
};

Timing Time(SceneDescription scene, long long prep_steps, long long steps) {
  // Settle quickly (0.25 t_R, accuracy irrelevant; for clumps at most the contact rule's stable
  // 0.3 t_crit, which the scene refuses above), then time at the default step.
  auto dt = ChooseTimeStep(scene);
  SceneDescription prep = scene;
  prep.time_step = 0.25 * dt->rayleigh_time;
  if (dt->rule == TimeStepRule::kContact) {
    prep.time_step = std::min(prep.time_step, 0.3 * dt->contact.critical_step);
  }
  auto world = BuildWorld(prep);
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", world.status().message().c_str());
    std::exit(1);
  }
  for (long long i = 0; i < prep_steps; ++i) {
    if (!world->Step().ok()) std::exit(1);
  }
  // Continue the same world at the production step.
  WorldState state = world->ExportState();
  scene.time_step = dt->time_step;
  auto timed = BuildWorld(scene);
  if (!timed.ok() || !timed->ImportState(state).ok()) std::exit(1);
  const auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < steps; ++i) {
    if (!timed->Step().ok()) std::exit(1);
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Timing t;
  t.members = timed->members().size();
  t.member_steps_per_second = static_cast<double>(steps) * t.members / sec;
  t.contacts_per_member = static_cast<double>(timed->Contacts().size()) / t.members;
  t.rebuilds = timed->neighbors().rebuild_count();
  t.skin = timed->settings().neighbor_skin;
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_clump_bed LIBRARY.h5 [--clumps N] [--prep-steps N] [--steps N] [--threads N]\n");
    return 2;
  }
  int clumps = 500, threads = 0;
  long long prep_steps = 20000, steps = 2000;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--clumps")) clumps = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--prep-steps")) prep_steps = std::atoll(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--steps")) steps = std::atoll(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
  }
  if (threads > 0) omp_set_num_threads(threads);
  auto library = ReadTemplateLibrary(argv[1]);
  if (!library.ok() || library->empty()) {
    std::fprintf(stderr, "%s: %s\n", argv[1], library.ok() ? "no templates" : library.status().message().c_str());
    return 1;
  }
  const double density = 2600.0, box = 25e-3;
  const Material material{"paper_sand", 5e7, 0.15, 0.3, 0.4, 0.0};

  SceneDescription clump_scene;
  clump_scene.materials = {material};
  clump_scene.gravity = Vec3(0, 0, -9.81);
  clump_scene.duration = 1.0;
  double reach_max = 0.0;
  for (const ShapeTemplate& t : library.value()) {
    ClumpType type;
    type.name = t.name;
    for (const Sphere& s : t.spheres) {
      type.member_offsets.push_back(s.center);
      type.member_radii.push_back(s.radius);
      reach_max = std::max(reach_max, s.center.norm() + s.radius);
    }
    type.volume = t.particle.volume;
    type.mass = density * t.particle.volume;
    type.principal_inertia = density * t.particle_frame.moments;
    clump_scene.clump_types.push_back(type);
  }
  const double cell = 2.05 * reach_max;
  const int per_row = std::max(1, static_cast<int>(box / cell));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> member_radii;
  for (int k = 0; k < clumps; ++k) {
    ClumpSpec c;
    c.type = k % static_cast<int>(clump_scene.clump_types.size());
    const int layer = k / (per_row * per_row), ix = k % per_row, iy = (k / per_row) % per_row;
    c.position = Vec3((ix + 0.5) * box / per_row, (iy + 0.5) * box / per_row, (layer + 0.5) * cell);
    c.orientation = Quat(u(rng), u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    clump_scene.clumps.push_back(c);
    for (double r : clump_scene.clump_types[static_cast<size_t>(c.type)].member_radii) member_radii.push_back(r);
  }
  auto plane = [](Vec3 p, Vec3 n) {
    Wall w;
    w.point = p;
    w.normal = n;
    return w;
  };
  const std::vector<Wall> walls = {plane(Vec3::Zero(), Vec3::UnitZ()), plane(Vec3::Zero(), Vec3::UnitX()),
                                   plane(Vec3(box, 0, 0), -Vec3::UnitX()), plane(Vec3::Zero(), Vec3::UnitY()),
                                   plane(Vec3(0, box, 0), -Vec3::UnitY())};
  clump_scene.walls = walls;

  // Plain spheres: the same member count and radii, on a lattice in the same box.
  SceneDescription sphere_scene;
  sphere_scene.materials = {material};
  sphere_scene.gravity = clump_scene.gravity;
  sphere_scene.duration = 1.0;
  sphere_scene.walls = walls;
  double r_max = 0.0;
  for (double r : member_radii) r_max = std::max(r_max, r);
  const double scell = 2.1 * r_max;
  const int srow = std::max(1, static_cast<int>(box / scell));
  for (size_t k = 0; k < member_radii.size(); ++k) {
    SphereSpec s;
    s.radius = member_radii[k];
    s.density = density;
    const size_t layer = k / static_cast<size_t>(srow * srow);
    const int ix = static_cast<int>(k % static_cast<size_t>(srow)), iy = static_cast<int>((k / static_cast<size_t>(srow)) % static_cast<size_t>(srow));
    s.position = Vec3((ix + 0.5) * box / srow, (iy + 0.5) * box / srow, (static_cast<double>(layer) + 0.5) * scell);
    sphere_scene.spheres.push_back(s);
  }

  std::printf("%d clumps from %zu templates (%zu member spheres, %.1f per clump); %lld prep + %lld timed steps, %d thread(s)\n",
              clumps, clump_scene.clump_types.size(), member_radii.size(),
              static_cast<double>(member_radii.size()) / clumps, prep_steps, steps, omp_get_max_threads());
  const Timing c = Time(clump_scene, prep_steps, steps);
  const Timing s = Time(sphere_scene, prep_steps, steps);
  std::printf("  clumps : %.3e member-sphere-steps/s (%.2f contacts per member, skin %.3g m, %d list builds)\n",
              c.member_steps_per_second, c.contacts_per_member, c.skin, c.rebuilds);
  std::printf("  spheres: %.3e member-sphere-steps/s (%.2f contacts per sphere, skin %.3g m, %d list builds)\n",
              s.member_steps_per_second, s.contacts_per_member, s.skin, s.rebuilds);
  std::printf("  cost of a clump member / a plain sphere = %.2f\n", s.member_steps_per_second / c.member_steps_per_second);
  return 0;
}
