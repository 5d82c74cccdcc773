// Is a direct shear test of realistic clumps converged at the contact rule's step? A specimen of
// `--clumps` (default 200) NIST-sand clumps of 30 members (the paper's filling capped at 30,
// filled on the spot), 1–2 mm, 10 × 10 mm box, consolidated to 50 kPa, then sheared to 20 % at
// `--velocity` (default 0.02 m/s) under the contact rule at 0.1 t_crit and at a 4× smaller step
// (0.025 t_crit); also at the Rayleigh rule's 0.1 t_R with `--rayleigh`. The sphere criterion:
// peak and residual τ/σn within 1 % of the 4× smaller step. `--control` adds a run at 0.095
// t_crit: two runs at nearly the same step diverge like any two runs of a granular specimen, so
// their difference is the scatter against which the step's error is read. `--seed` picks the
// specimen. `--fractions a,b,...` runs the contact rule at those fractions of t_crit instead
// (the first is the reference of the % columns).
//
//   bench_clump_shear_convergence [--library DIR] [--clumps 200] [--velocity 0.02] [--rayleigh]
//                                 [--control] [--seed 1] [--fractions a,b,...]
//
// One thread; CPU time per shear test.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/scenes/direct_shear.h"
#include "engine/scenes/specimen.h"
#include "engine/scenes/template_shape_source.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/shape_template.h"

namespace {

using namespace graindem;  // NOLINT

double CpuNow() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Outcome {
  double peak = 0.0, residual = 0.0, seconds = 0.0, dt = 0.0;
  long long steps = 0;
  std::string rule;
};

Outcome Shear(const Specimen& sp, TimeStepRule rule, double fraction, double velocity) {
  DirectShearOptions d;
  d.shear_velocity_m_s = velocity;
  d.time_step_rule = rule;
  if (rule == TimeStepRule::kRayleigh) d.rayleigh_fraction = fraction;
  else d.contact_fraction = fraction;
  d.sample_interval_ratio = 0.005;
  d.keep_force_chains = false;
  d.snapshot_ratios = {};
  d.peak_snapshot = false;
  const double t0 = CpuNow();
  auto r = RunDirectShear(sp, d);
  Outcome o;
  o.seconds = CpuNow() - t0;
  if (!r.ok()) {
    std::fprintf(stderr, "shear failed: %s\n", r.status().message().c_str());
    std::exit(1);
  }
  o.peak = r->peak_shear_stress_pa / r->normal_stress_target_pa;
  o.residual = r->residual_shear_stress_pa / r->normal_stress_target_pa;
  o.dt = r->time_step_s;
  o.steps = r->steps;
  o.rule = r->time_step_rule;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  std::string library = "data/nist-sand-sh/MA106A-1-fine";
  int clumps = 200;
  double velocity = 0.02;
  bool rayleigh = false, control = false;
  unsigned seed = 1;
  std::vector<double> fractions;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--rayleigh") rayleigh = true;
    else if (a == "--control") control = true;
    else if (a == "--fractions" && i + 1 < argc) {
      std::string list = argv[++i];
      for (size_t at = 0; at < list.size();) {
        const size_t comma = std::min(list.find(',', at), list.size());
        fractions.push_back(std::atof(list.substr(at, comma - at).c_str()));
        at = comma + 1;
      }
    }
    else if (a == "--seed" && i + 1 < argc) seed = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (a == "--library" && i + 1 < argc) library = argv[++i];
    else if (a == "--clumps" && i + 1 < argc) clumps = std::atoi(argv[++i]);
    else if (a == "--velocity" && i + 1 < argc) velocity = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_clump_shear_convergence [--library DIR] [--clumps N] "
                           "[--velocity M_S] [--rayleigh] [--control] [--seed N] "
                           "[--fractions a,b,...]\n");
      return 2;
    }
  }
  omp_set_num_threads(1);
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(library)) {
    if (e.path().extension() == ".dat") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  ShapeTemplateOptions topt;
  topt.method = FillingMethod::kPaper;
  topt.filling.max_spheres = 30;
  std::vector<TemplateShape> shapes;
  double members = 0.0;
  for (const std::string& f : files) {
    auto surface = ReadNistShFile(f);
    if (!surface.ok()) return 1;
    auto t = BuildShapeTemplate(*surface, std::filesystem::path(f).stem().string(), f, topt);
    if (!t.ok()) return 1;
    shapes.push_back(ToTemplateShape(*t));
    members += static_cast<double>(shapes.back().members.size());
  }
  auto source = TemplateShapeSource::Create(shapes, "nist-paper-30");
  if (!source.ok()) {
    std::fprintf(stderr, "%s\n", source.status().message().c_str());
    return 1;
  }
  SpecimenOptions so;
  so.count = clumps;
  so.sizes.basis = SizeBasis::kByNumber;  // as measured in docs/performance.md
  so.box_x_m = so.box_y_m = 10e-3;
  so.height_m = 60e-3;
  so.shape_source = std::make_shared<TemplateShapeSource>(std::move(*source));
  so.time_step_rule = TimeStepRule::kContact;
  so.contact_fraction = 0.25;  // frictionless consolidation: the specimen is shared by all tests
  so.consolidation.wall_speed_m_s = 0.3;
  so.consolidation.target_stress_pa = 50e3;
  so.consolidation.max_time_s = 0.5;
  so.seed = seed;
  const double t0 = CpuNow();
  auto sp = MakeSpecimen(so);
  if (!sp.ok()) {
    std::fprintf(stderr, "specimen failed: %s\n", sp.status().message().c_str());
    return 1;
  }
  std::printf("# %d clumps of %zu templates (%.1f members each), 10 x 10 mm box, 50 kPa, shear to "
              "20 %% at %.3g m/s; specimen (seed %u) made in %.0f s of CPU\n\n",
              clumps, shapes.size(), members / static_cast<double>(shapes.size()), velocity, seed,
              CpuNow() - t0);
  std::printf("| rule | step [s] | steps | CPU time [s] | peak tau/sigma | residual tau/sigma | "
              "peak vs 4x smaller | residual vs 4x smaller |\n|---|---|---|---|---|---|---|---|\n");
  std::vector<std::pair<std::string, Outcome>> rows;
  if (!fractions.empty()) {
    for (double f : fractions) {
      char name[64];
      std::snprintf(name, sizeof name, "contact %g t_crit", f);
      rows.push_back({name, Shear(*sp, TimeStepRule::kContact, f, velocity)});
    }
  } else {
    rows = {{"contact 0.025 t_crit (reference)",
             Shear(*sp, TimeStepRule::kContact, 0.025, velocity)},
            {"contact 0.1 t_crit", Shear(*sp, TimeStepRule::kContact, 0.1, velocity)}};
  }
  const Outcome fine = rows.front().second;
  if (control) {
    rows.push_back({"contact 0.095 t_crit (control)",
                    Shear(*sp, TimeStepRule::kContact, 0.095, velocity)});
  }
  if (rayleigh) {
    rows.push_back({"Rayleigh 0.1 t_R", Shear(*sp, TimeStepRule::kRayleigh, 0.1, velocity)});
  }
  for (const auto& [name, o] : rows) {
    std::printf("| %s | %.3e | %lld | %.0f | %.4f | %.4f | %+.2f %% | %+.2f %% |\n", name.c_str(),
                o.dt, o.steps, o.seconds, o.peak, o.residual, 100.0 * (o.peak / fine.peak - 1.0),
                100.0 * (o.residual / fine.residual - 1.0));
  }
  std::printf("\n%s\n", rows.back().second.rule.c_str());
  return 0;
}
