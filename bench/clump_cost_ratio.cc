// The measure that matters for realistic shapes: the cost of a simulated second of a settled bed
// of N clumps against the same N particles as volume-equivalent spheres, both on the engine's
// default step (and the clumps also on the contact rule).
//
//   bench_clump_cost_ratio --library data/nist-sand-sh/MA106A-1-fine --method paper --max-spheres 30
//   bench_clump_cost_ratio --library build/share/graindem/templates/nist-sand.h5   (built-in)
//       [--clumps 400] [--steps 400] [--work DIR] [--only clumps|spheres] [--rules LIST]
//       [--builds N]   (also time N neighbour-list builds of the settled clump bed)
//
// A folder of NIST SH files is filled on the spot (method paper: Ferellec–McDowell with the
// library's defaults and `--max-spheres`; optimized: the optimised filling); a template library
// file `.h5` is read as is. Clump k is template k mod T scaled to an equivalent radius r_eq
// uniform in 0.4–0.6 mm (paper material, 2600 kg/m³, e = 0.3, μ = 0.4), sphere k the sphere of
// the same r_eq. Both beds are rained into the same box (5 × 5 lattice sites, jittered
// sideways; floor and four walls) and settled (0.03 s of fall under 10 g, then 0.06 s under 1 g;
// cached in WORK with the filled templates), then timed for `--steps` steps on one thread: CPU
// seconds per step (CLOCK_PROCESS_CPUTIME_ID) / Δt = CPU seconds per
// simulated second. Under `valgrind --tool=callgrind --collect-atstart=no` only the timed steps
// are counted.
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_TOGGLE_COLLECT
#endif

#include "bench/bench_templates.h"
#include "engine/io/template_library.h"
#include "engine/scenes/scene.h"
#include "engine/scenes/template_shape_source.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/shape_template.h"

namespace {

using namespace graindem;

double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Raw dump of a WorldState (bench cache only).
template <typename T>
void Put(std::ofstream& o, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  o.write(reinterpret_cast<const char*>(&n), sizeof n);
  o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <typename T>
bool Get(std::ifstream& in, std::vector<T>& v) {
  std::uint64_t n = 0;
  if (!in.read(reinterpret_cast<char*>(&n), sizeof n) || n > (1ull << 32)) return false;
  v.resize(n);
  return static_cast<bool>(
      in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))));
}
void Save(const std::string& path, const WorldState& s) {
  std::ofstream o(path, std::ios::binary);
  o.write(reinterpret_cast<const char*>(&s.time), sizeof s.time);
  o.write(reinterpret_cast<const char*>(&s.step), sizeof s.step);
  Put(o, s.position), Put(o, s.velocity), Put(o, s.angular_velocity), Put(o, s.force);
  Put(o, s.torque), Put(o, s.orientation), Put(o, s.angular_momentum), Put(o, s.wall_point);
  Put(o, s.wall_velocity), Put(o, s.pair_i), Put(o, s.pair_j), Put(o, s.pair_shear);
  Put(o, s.wall_sphere), Put(o, s.wall_index), Put(o, s.wall_shear);
}
bool Load(const std::string& path, WorldState& s) {
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(&s.time), sizeof s.time)) return false;
  if (!in.read(reinterpret_cast<char*>(&s.step), sizeof s.step)) return false;
  return Get(in, s.position) && Get(in, s.velocity) && Get(in, s.angular_velocity) &&
         Get(in, s.force) && Get(in, s.torque) && Get(in, s.orientation) &&
         Get(in, s.angular_momentum) && Get(in, s.wall_point) && Get(in, s.wall_velocity) &&
         Get(in, s.pair_i) && Get(in, s.pair_j) && Get(in, s.pair_shear) &&
         Get(in, s.wall_sphere) && Get(in, s.wall_index) && Get(in, s.wall_shear);
}

World MustBuild(const SceneDescription& scene) {
  StatusOr<World> w = BuildWorld(scene);
  if (!w.ok()) {
    std::fprintf(stderr, "%s\n", w.status().message().c_str());
    std::exit(1);
  }
  return std::move(*w);
}

void MustStep(World& w) {
  const Status s = w.Step();
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    std::exit(1);
  }
}

// Rains the scene's bodies under 10 g for 0.03 s, then settles under 1 g for 0.06 s, at 0.25 of
// the contact rule's critical step (clumps) or 0.25 t_R (spheres): accuracy is irrelevant here.
WorldState Settle(SceneDescription scene, const std::string& cache) {
  WorldState state;
  if (Load(cache, state)) {
    std::printf("  settled bed read from %s\n", cache.c_str());
    return state;
  }
  const bool clumps = !scene.clumps.empty();
  scene.time_step_rule = clumps ? TimeStepRule::kContact : TimeStepRule::kRayleigh;
  scene.contact_fraction = 0.25;
  scene.rayleigh_fraction = 0.25;
  scene.gravity = Vec3(0, 0, -98.1);
  World fall = MustBuild(scene);
  const double dt = fall.time_step();
  const auto fall_steps = static_cast<long long>(0.03 / dt);
  const double t0 = CpuSeconds();
  for (long long i = 0; i < fall_steps; ++i) MustStep(fall);
  scene.gravity = Vec3(0, 0, -9.81);
  World settle = MustBuild(scene);
  if (!settle.ImportState(fall.ExportState()).ok()) std::exit(1);
  const auto settle_steps = static_cast<long long>(0.06 / dt);
  for (long long i = 0; i < settle_steps; ++i) MustStep(settle);
  state = settle.ExportState();
  std::printf("  settled in %lld + %lld steps of %.3g s (%.0f s of CPU), kinetic energy %.3g J\n",
              fall_steps, settle_steps, dt, CpuSeconds() - t0,
              settle.TranslationalKineticEnergy() + settle.RotationalKineticEnergy());
  std::filesystem::create_directories(std::filesystem::path(cache).parent_path());
  Save(cache, state);
  return state;
}

struct Cost {
  double dt = 0.0;                // [s]
  double cpu_per_step = 0.0;      // [s]
  Index members = 0;
  double contacts_per_member = 0.0;
  Index rebuilds = 0;
  std::string rule;
  double CpuPerSimulatedSecond() const { return cpu_per_step / dt; }
};

// CPU seconds of one neighbour-list build of the settled state, per member sphere (a fresh list,
// `builds` times; under callgrind only these builds are counted).
double TimeBuilds(const SceneDescription& scene, const WorldState& state, int builds) {
  World w = MustBuild(scene);
  if (!w.ImportState(state).ok()) std::exit(1);
  MustStep(w);
  const Index n = w.members().size();
  const Index* body = w.has_clumps() ? w.members().body.data() : nullptr;
  CALLGRIND_TOGGLE_COLLECT;
  const double t0 = CpuSeconds();
  for (int b = 0; b < builds; ++b) {
    NeighborList list;
    list.Build(w.sphere_positions(), w.members().radius.data(), body, n,
               w.settings().neighbor_skin);
  }
  const double cpu = CpuSeconds() - t0;
  CALLGRIND_TOGGLE_COLLECT;
  return cpu / builds / static_cast<double>(n);
}

Cost Time(SceneDescription scene, const WorldState& state, TimeStepRule rule, long long steps) {
  scene.time_step_rule = rule;
  World w = MustBuild(scene);
  if (!w.ImportState(state).ok()) {
    std::fprintf(stderr, "state does not fit the scene\n");
    std::exit(1);
  }
  MustStep(w);  // neighbour list and forces of this state
  const Index builds_before = w.neighbors().rebuild_count();
  CALLGRIND_TOGGLE_COLLECT;
  const double t0 = CpuSeconds();
  for (long long i = 0; i < steps; ++i) MustStep(w);
  const double cpu = CpuSeconds() - t0;
  CALLGRIND_TOGGLE_COLLECT;
  Cost c;
  c.dt = w.time_step();
  c.cpu_per_step = cpu / static_cast<double>(steps);
  c.members = w.members().size();
  c.contacts_per_member = static_cast<double>(w.Contacts().size()) / static_cast<double>(c.members);
  c.rebuilds = w.neighbors().rebuild_count() - builds_before;
  c.rule = TimeStepRuleName(rule);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string library, work = "bench_clump_cost_ratio_work", only, method = "paper";
  int clumps = 400, max_spheres = 30, builds = 0;
  long long steps = 400;
  std::string rules = "rayleigh,contact";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--library") library = argv[i + 1];
    else if (a == "--method") method = argv[i + 1];
    else if (a == "--max-spheres") max_spheres = std::atoi(argv[i + 1]);
    else if (a == "--clumps") clumps = std::atoi(argv[i + 1]);
    else if (a == "--steps") steps = std::atoll(argv[i + 1]);
    else if (a == "--work") work = argv[i + 1];
    else if (a == "--only") only = argv[i + 1];
    else if (a == "--rules") rules = argv[i + 1];
    else if (a == "--builds") builds = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (library.empty() || clumps < 1 || steps < 1 || (method != "paper" && method != "optimized")) {
    std::fprintf(stderr,
                 "usage: bench_clump_cost_ratio --library DIR|FILE.h5 [--method paper|optimized] "
                 "[--max-spheres N] [--clumps N ≥ 1] [--steps N ≥ 1] [--work DIR] "
                 "[--only clumps|spheres] [--rules rayleigh,contact,auto] [--builds N]\n");
    return 2;
  }
  omp_set_num_threads(1);
  // A folder's filling is kept in WORK as a library file, read as is by later runs.
  const std::string tag = std::filesystem::path(library).filename().string() + "_" + method + "_" +
                          std::to_string(max_spheres) + "_" + std::to_string(clumps);
  const std::string filled = work + "/templates_" + tag + ".h5";
  const bool folder = std::filesystem::is_directory(library);
  auto lib = bench::LoadBenchTemplates(folder && std::filesystem::exists(filled) ? filled : library,
                           method == "paper", max_spheres);
  if (folder && lib.ok() && !std::filesystem::exists(filled)) {
    std::filesystem::create_directories(work);
    if (Status w = WriteTemplateLibrary(filled, *lib); !w.ok()) {
      std::fprintf(stderr, "%s\n", w.message().c_str());
    }
  }
  if (!lib.ok() || lib->empty()) {
    std::fprintf(stderr, "%s: %s\n", library.c_str(),
                 lib.ok() ? "no templates" : lib.status().message().c_str());
    return 1;
  }
  std::vector<TemplateShape> shapes;
  double members_sum = 0.0, reach_per_r_eq = 0.0;
  for (const ShapeTemplate& t : *lib) {
    shapes.push_back(ToTemplateShape(t));
    const TemplateShape& s = shapes.back();
    const double r_eq = std::cbrt(3.0 * s.volume_m3 / (4.0 * std::numbers::pi));
    for (const Sphere& m : s.members) {
      reach_per_r_eq = std::max(reach_per_r_eq, (m.center.norm() + m.radius) / r_eq);
    }
  }

  const double density = 2600.0;
  const Material material{"paper_sand", 5e7, 0.15, 0.3, 0.4, 0.0};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r_top = 0.6e-3;
  const double spacing = 2.05 * reach_per_r_eq * r_top;
  const int per_row = 5;
  const double box = per_row * spacing;
  auto plane = [](Vec3 p, Vec3 n) {
    Wall w;
    w.point = p;
    w.normal = n;
    return w;
  };
  SceneDescription clump_scene, sphere_scene;
  for (SceneDescription* s : {&clump_scene, &sphere_scene}) {
    s->materials = {material};
    s->gravity = Vec3(0, 0, -9.81);
    s->duration = 1.0;
    s->walls = {plane(Vec3::Zero(), Vec3::UnitZ()), plane(Vec3::Zero(), Vec3::UnitX()),
                plane(Vec3(box, 0, 0), -Vec3::UnitX()), plane(Vec3::Zero(), Vec3::UnitY()),
                plane(Vec3(0, box, 0), -Vec3::UnitY())};
  }
  for (int k = 0; k < clumps; ++k) {
    const TemplateShape& s = shapes[static_cast<size_t>(k) % shapes.size()];
    const double r_eq = 0.4e-3 + 0.2e-3 * u(rng);
    const double scale = r_eq / std::cbrt(3.0 * s.volume_m3 / (4.0 * std::numbers::pi));
    ClumpType type;
    type.name = s.name + "-" + std::to_string(k);
    for (const Sphere& m : s.members) {
      type.member_offsets.push_back(scale * m.center);
      type.member_radii.push_back(scale * m.radius);
    }
    type.volume = s.volume_m3 * scale * scale * scale;
    type.mass = density * type.volume;
    type.principal_inertia = density * s.principal_moments_m5 * std::pow(scale, 5);
    members_sum += static_cast<double>(s.members.size());
    clump_scene.clump_types.push_back(type);
    const int layer = k / (per_row * per_row), ix = k % per_row, iy = (k / per_row) % per_row;
    // Lattice sites jittered sideways so the spheres do not stack in columns.
    const Vec3 at((ix + 0.5 + 0.3 * (u(rng) - 0.5)) * spacing,
                  (iy + 0.5 + 0.3 * (u(rng) - 0.5)) * spacing, (layer + 0.5) * spacing);
    ClumpSpec c;
    c.type = k;
    c.position = at;
    c.orientation = Quat(u(rng), u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    clump_scene.clumps.push_back(c);
    SphereSpec sp;
    sp.position = at;
    sp.radius = r_eq;
    sp.density = density;
    sphere_scene.spheres.push_back(sp);
  }
  const std::string filling =
      folder ? method + " filling, max " + std::to_string(max_spheres) + " spheres" : "read as is";
  std::printf("# %d particles of %zu templates from %s (%s): %.1f members per clump; one thread, "
              "%lld timed steps\n",
              clumps, shapes.size(), library.c_str(), filling.c_str(), members_sum / clumps,
              steps);
  Cost sphere;
  if (only != "clumps") {
    const WorldState settled = Settle(sphere_scene, work + "/spheres_" + tag + ".bin");
    sphere = Time(sphere_scene, settled, TimeStepRule::kRayleigh, steps);
    std::printf("spheres (%s rule): dt = %.3e s, %.3e s of CPU per step, %.1f ns per sphere-step, "
                "%.2f contacts per sphere, %d list builds; %.3g s of CPU per simulated second\n",
                sphere.rule.c_str(), sphere.dt, sphere.cpu_per_step,
                1e9 * sphere.cpu_per_step / sphere.members, sphere.contacts_per_member,
                sphere.rebuilds, sphere.CpuPerSimulatedSecond());
  }
  if (only == "spheres") return 0;
  const WorldState settled = Settle(clump_scene, work + "/clumps_" + tag + ".bin");
  if (builds > 0) {
    std::printf("clumps: one neighbour-list build of the settled bed = %.1f ns of CPU per member "
                "(%d builds)\n", 1e9 * TimeBuilds(clump_scene, settled, builds), builds);
  }
  size_t from = 0;
  while (from <= rules.size()) {
    const size_t to = std::min(rules.find(',', from), rules.size());
    const std::string name = rules.substr(from, to - from);
    from = to + 1;
    StatusOr<TimeStepRule> rule = ParseTimeStepRule(name, "--rules");
    if (!rule.ok()) {
      std::fprintf(stderr, "%s\n", rule.status().message().c_str());
      return 2;
    }
    const Cost c = Time(clump_scene, settled, *rule, steps);
    std::printf("clumps  (%s rule): dt = %.3e s, %.3e s of CPU per step, %.1f ns per member-step, "
                "%.2f contacts per member, %d list builds; %.3g s of CPU per simulated second",
                c.rule.c_str(), c.dt, c.cpu_per_step, 1e9 * c.cpu_per_step / c.members,
                c.contacts_per_member, c.rebuilds, c.CpuPerSimulatedSecond());
    if (sphere.dt > 0.0) {
      std::printf("\n    ratio clumps / spheres per simulated second = %.1f  (= %.2f× the steps × "
                  "%.1f× the members × %.2f× the cost per member-step)",
                  c.CpuPerSimulatedSecond() / sphere.CpuPerSimulatedSecond(), sphere.dt / c.dt,
                  static_cast<double>(c.members) / sphere.members,
                  (c.cpu_per_step / c.members) / (sphere.cpu_per_step / sphere.members));
    }
    std::printf("\n");
  }
  return 0;
}
