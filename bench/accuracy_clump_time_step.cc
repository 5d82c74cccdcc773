// The contact time-step rule for clumps against the Rayleigh rule (docs/stability.md, "Clumps:
// the contact rule"; docs/performance.md, "Time step of clumps").
//
//   bench_accuracy_clump_time_step [--gas-steps N] [--library LIB.h5|SH_DIR ...]
//                                  [--max-spheres N] [--only-library] [--paper]
//                                  [--stress PA] [--restitution E] [--only-boundary]
//   e.g. --library data/nist-sand-sh/MA106A-1-fine --only-library        (built-in filling)
//        --library data/nist-sand-sh/MA106A-1-fine --max-spheres 30 --only-library
//
// 1. Impacts of the bump clump (tests/stability/clump_step_scenes.h) on its eccentric and on its
//    central 0.1 mm member, against a wall and against a second clump, at 0.1, 1 and 10 m/s,
//    e = 0.3 and 0.9 (stiff material, E = 1e11 Pa, μ = 0): normal restitution at the contact
//    point and kinetic energy after the impact, under the Rayleigh rule (0.1 t_R) and the
//    contact rule (0.1 t_crit), each against the same impact at a step 10× below the smaller of
//    the two (the converged reference).
// 2. The elastic clump gas (27 clumps, e = 1, μ = 0): total energy over --gas-steps steps
//    (default 1e5) at 0.1 t_crit, and over the same simulated time at 0.1 t_R.
// 3. The stability boundary: the gas and a 10 m/s eccentric wall impact (e = 0.9) at k t_crit,
//    k = 0.1 … 4.
// 4. For each template library (or folder of NIST SH files, filled here) given: the step of a specimen of those clumps (equivalent radius
//    0.5 mm, paper material, consolidation at 100 kPa; the load the specimen stage assumes) under
//    both rules, and the steps per simulated second.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <filesystem>

#include "engine/io/template_library.h"
#include "engine/scenes/template_shape_source.h"
#include "engine/shape/nist_sh_file.h"
#include "tests/stability/clump_step_scenes.h"

namespace {

using namespace graindem;             // NOLINT
using namespace graindem::stability;  // NOLINT

bool g_paper = false;  // --paper: the paper's soft material (E = 5e7 Pa) instead of E = 1e11 Pa

Material ImpactMaterial(double e) { return g_paper ? Paper(e, 0.0) : Stiff(e, 0.0); }

void Impacts() {
  std::printf("## Impacts of the bump clump (E = %g Pa, ν = 0.15, μ = 0)\n\n",
              ImpactMaterial(1.0).youngs_modulus_pa);
  std::printf(
      "| target | bump | v [m/s] | e | rule | dt [s] | steps in contact | e measured | "
      "Δe vs ref | ΔKE/KE0 vs ref | max δ/r |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (bool wall : {true, false}) {
    for (bool eccentric : {true, false}) {
      for (double v : {0.1, 1.0, 10.0}) {
        for (double e : {0.3, 0.9}) {
          ClumpImpactOptions o;
          o.wall = wall;
          o.eccentric = eccentric;
          o.speed = v;
          o.material = ImpactMaterial(e);
          o.rule = StepRule::kRayleigh;
          const ClumpImpactResult old_rule = RunClumpImpact(o);
          o.rule = StepRule::kContact;
          const ClumpImpactResult new_rule = RunClumpImpact(o);
          o.rule = StepRule::kGiven;
          o.time_step = 0.1 * std::min(old_rule.time_step, new_rule.time_step);
          const ClumpImpactResult ref = RunClumpImpact(o);
          for (const ClumpImpactResult* r : {&old_rule, &new_rule}) {
            if (!r->status.ok()) {
              std::printf("| %s | %s | %g | %g | %s | failed: %s |\n", wall ? "wall" : "clump",
                          eccentric ? "eccentric" : "central", v, e,
                          r == &old_rule ? "0.1 t_R" : "0.1 t_crit", r->status.message().c_str());
              continue;
            }
            std::printf("| %s | %s | %g | %g | %s | %.3g | %d | %.4f | %+.4f | %+.2e | %.3f |\n",
                        wall ? "wall" : "clump", eccentric ? "eccentric" : "central", v, e,
                        r == &old_rule ? "0.1 t_R" : "0.1 t_crit", r->time_step, r->contact_steps,
                        r->restitution, r->restitution - ref.restitution,
                        r->kinetic_ratio - ref.kinetic_ratio, r->max_overlap_ratio);
          }
          std::printf("| | | | | reference | %.3g | %d | %.4f | | | %.3f |\n", ref.time_step,
                      ref.contact_steps, ref.restitution, ref.max_overlap_ratio);
        }
      }
    }
  }
  std::printf("\n");
}

void Gas(std::int64_t steps) {
  std::printf("## Elastic clump gas (27 bump clumps, e = 1, μ = 0, E = %g Pa)\n\n",
              ImpactMaterial(1.0).youngs_modulus_pa);
  std::printf(
      "| rule | dt [s] | steps | simulated [s] | worst abs(E/E0 - 1) | final | CPU [s] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  ClumpGasOptions o;
  o.material = ImpactMaterial(1.0);
  o.rule = StepRule::kContact;
  auto t0 = std::chrono::steady_clock::now();
  const ClumpGasResult n = RunClumpGas(o, steps);
  double cpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("| 0.1 t_crit | %.3g | %lld | %.3g | %.2e | %.2e | %.1f |%s\n", n.time_step,
              static_cast<long long>(n.steps_run), n.time_step * static_cast<double>(n.steps_run),
              n.worst_energy_error, n.final_energy_error, cpu,
              n.status.ok() ? "" : (" " + n.status.message()).c_str());
  o.rule = StepRule::kRayleigh;
  const double dt_old = ChooseTimeStep(ClumpGasScene(o)).value().time_step;
  const auto old_steps =
      static_cast<std::int64_t>(std::llround(n.time_step * static_cast<double>(steps) / dt_old));
  t0 = std::chrono::steady_clock::now();
  const ClumpGasResult r = RunClumpGas(o, old_steps, 100);
  cpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("| 0.1 t_R | %.3g | %lld | %.3g | %.2e | %.2e | %.1f |%s\n\n", r.time_step,
              static_cast<long long>(r.steps_run), r.time_step * static_cast<double>(r.steps_run),
              r.worst_energy_error, r.final_energy_error, cpu,
              r.status.ok() ? "" : (" " + r.status.message()).c_str());
  std::printf("gas step chosen: %s\n\n", n.choice.Describe().c_str());
}

// value with `digits` significant digits, or why the run stopped.
std::string Cell(const Status& st, int digits, double value) {
  char b[96];
  if (st.ok()) {
    std::snprintf(b, sizeof b, "%.*g", digits, value);
  } else {
    std::snprintf(b, sizeof b, "stopped: %.50s", st.message().c_str());
  }
  return b;
}

void Boundary() {
  std::printf("## Stability boundary: steps of k t_crit\n\n");
  std::printf("| k | gas: worst abs(E/E0 - 1) | 10 m/s eccentric wall impact, e = 0.9: e | "
              "same, e = 0.3: e |\n|---|---|---|---|\n");
  ClumpGasOptions g;
  g.material = ImpactMaterial(1.0);
  const double t_crit = ChooseTimeStep(ClumpGasScene(g)).value().contact.critical_step;
  ClumpImpactOptions io;
  io.speed = 10.0;
  io.material = ImpactMaterial(0.9);
  const double t_io = ChooseTimeStep(ClumpImpactScene(io)).value().contact.critical_step;
  ClumpImpactOptions damped = io;
  damped.material = ImpactMaterial(0.3);
  const double t_damped =
      ChooseTimeStep(ClumpImpactScene(damped)).value().contact.critical_step;
  for (double k : {0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 4.0}) {
    g.rule = StepRule::kGiven;
    g.time_step = k * t_crit;
    // The same simulated time as 20 000 steps at 0.1 t_crit.
    const auto steps = static_cast<std::int64_t>(std::llround(20000 * 0.1 / k));
    const ClumpGasResult r = RunClumpGas(g, steps, 1);
    io.rule = StepRule::kGiven;
    io.time_step = k * t_io;
    const ClumpImpactResult ir = RunClumpImpact(io);
    damped.rule = StepRule::kGiven;
    damped.time_step = k * t_damped;
    const ClumpImpactResult dr = RunClumpImpact(damped);
    std::printf("| %g | %s | %s | %s |\n", k,
                Cell(r.status, 3, r.worst_energy_error).c_str(),
                Cell(ir.status, 4, ir.restitution).c_str(),
                Cell(dr.status, 4, dr.restitution).c_str());
  }
  std::printf("\ngas t_crit = %.4g s; impact t_crit = %.4g s (e = 0.9), %.4g s (e = 0.3)\n\n",
              t_crit, t_io, t_damped);
}

// Templates of every SH file in `dir` with the paper's filling (max_spheres 0: no cap).
StatusOr<std::vector<ShapeTemplate>> BuildTemplates(const std::string& dir, int max_spheres) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".dat") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<ShapeTemplate> out;
  ShapeTemplateOptions options;
  options.filling.max_spheres = max_spheres;
  for (const std::string& f : files) {
    StatusOr<ShSurface> surface = ReadNistShFile(f);
    if (!surface.ok()) return surface.status();
    StatusOr<ShapeTemplate> t = BuildShapeTemplate(
        *surface, std::filesystem::path(f).stem().string(), f, options);
    if (!t.ok()) return t.status();
    out.push_back(std::move(*t));
  }
  return out;
}

double g_stress = 100e3;       // --stress [Pa]
double g_restitution = 0.3;    // --restitution

void Library(const std::string& path, int max_spheres) {
  StatusOr<std::vector<ShapeTemplate>> lib =
      std::filesystem::is_directory(path) ? BuildTemplates(path, max_spheres)
                                          : ReadTemplateLibrary(path);
  if (!lib.ok()) {
    std::fprintf(stderr, "%s\n", lib.status().message().c_str());
    std::exit(1);
  }
  const Material paper{"paper_sand", 5e7, 0.15, g_restitution, 0.4, 0.0};
  const double density = 2600.0, r_eq = 0.5e-3;
  // The specimen stage's load (engine/scenes/specimen.cc): 2 (wall + servo + fall over 60 mm),
  // target stress 100 kPa.
  ContactLoad load;
  load.impact_speed = 2.0 * (0.1 + 0.05 + std::sqrt(2.0 * 9.81 * 60e-3));
  load.stress = g_stress;
  load.wall_materials = {0};
  std::printf("## Specimen step for %s, max spheres %d (r_eq = 0.5 mm, paper material, e = %g, "
              "%.3g m/s, %.3g Pa)\n\n",
              path.c_str(), max_spheres, g_restitution, load.impact_speed, load.stress);
  std::printf(
      "| template | members | smallest r/r_eq | 0.1 t_R [s] | 0.1 t_crit [s] | ratio | "
      "limiting contact |\n|---|---|---|---|---|---|---|\n");
  double sum_old = 0, sum_new = 0, min_old = 1e9, min_new = 1e9;
  size_t members = 0;
  for (const ShapeTemplate& t : *lib) {
    const TemplateShape s = ToTemplateShape(t);
    const double scale = r_eq / std::cbrt(3.0 * s.volume_m3 / (4.0 * std::numbers::pi));
    ContactStepBody b;
    b.mass = density * s.volume_m3 * scale * scale * scale;
    b.inertia = density * s.principal_moments_m5 * std::pow(scale, 5);
    double r_small = 1e9;
    for (const Sphere& m : s.members) {
      b.offsets.push_back(m.center * scale);
      b.radii.push_back(m.radius * scale);
      r_small = std::min(r_small, m.radius * scale);
    }
    b.body = 0;
    b.first_member = 0;
    b.count = 100;
    std::vector<RayleighSphere> spheres;
    for (double r : b.radii) {
      spheres.push_back({r, density, paper.youngs_modulus_pa, paper.poisson_ratio, 0, 0});
    }
    TimeStepRequest req;
    req.rayleigh_fraction = 0.1;
    req.load = load;
    const TimeStepChoice old_rule = ChooseTimeStep(spheres, req);
    req.rule = TimeStepRule::kContact;
    const TimeStepChoice new_rule = ChooseTimeStep(spheres, {b}, MaterialTable({paper}), req);
    std::printf("| %s | %zu | %.3f | %.3g | %.3g | %.2f | %s, R* = %.3g mm, m_eff/m = %.3f |\n",
                t.name.c_str(), b.radii.size(), r_small / r_eq, old_rule.time_step,
                new_rule.time_step, new_rule.time_step / old_rule.time_step,
                new_rule.contact.wall ? "wall" : "pair", new_rule.contact.r_eff * 1e3,
                new_rule.contact.m_eff / b.mass);
    sum_old += old_rule.time_step;
    sum_new += new_rule.time_step;
    min_old = std::min(min_old, old_rule.time_step);
    min_new = std::min(min_new, new_rule.time_step);
    members += b.radii.size();
  }
  const double n = static_cast<double>(lib->size());
  std::printf(
      "\nmean members %.1f; specimen of all templates (smallest step of each rule): "
      "Rayleigh %.3g s = %.3g steps per simulated second, contact %.3g s = %.3g steps "
      "per simulated second: %.2f× fewer steps (template mean %.2f×)\n\n",
      static_cast<double>(members) / n, min_old, 1.0 / min_old, min_new, 1.0 / min_new,
      min_new / min_old, sum_new / sum_old);
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t gas_steps = 100000;
  std::vector<std::string> libraries;
  bool only_library = false, only_boundary = false;
  int max_spheres = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--gas-steps") && i + 1 < argc) {
      gas_steps = std::atoll(argv[++i]);
    } else if (!std::strcmp(argv[i], "--library") && i + 1 < argc) {
      libraries.emplace_back(argv[++i]);
    } else if (!std::strcmp(argv[i], "--max-spheres") && i + 1 < argc) {
      max_spheres = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--stress") && i + 1 < argc) {
      g_stress = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--restitution") && i + 1 < argc) {
      g_restitution = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--only-boundary")) {
      only_boundary = true;
    } else if (!std::strcmp(argv[i], "--paper")) {
      g_paper = true;
    } else if (!std::strcmp(argv[i], "--only-library")) {
      only_library = true;
    } else {
      std::fprintf(stderr,
                   "usage: bench_accuracy_clump_time_step [--gas-steps N] [--library LIB.h5]... "
                   "[--only-library]\n");
      return 2;
    }
  }
  for (const std::string& l : libraries) Library(l, max_spheres);
  if (only_library) return 0;
  if (!only_boundary) {
    Impacts();
    Gas(gas_steps);
  }
  Boundary();
  return 0;
}
