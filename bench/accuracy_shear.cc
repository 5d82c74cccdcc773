// Run time against error for the shear-test knobs (docs/performance.md, "Run time against
// error"): time-step fraction and shear velocity → peak and residual shear stress of a very
// small direct shear test (400 spheres, 10 × 10 mm box, σn = 50 kPa, μ = 0.4; the specimen of
// tests/scenes), against the most expensive setting of the same run. Each setting is run on
// `--specimens` specimens (different seeds); the table gives the mean difference from the
// reference setting on the same specimens and its standard error, so that a systematic error
// can be told from the specimen-to-specimen scatter of a box this small.
//   bench_accuracy_shear [--specimens N] [--quick] [--settings F:V,F:V,...]
//     (--settings replaces the sweep: time-step fractions F and shear velocities V [m/s])
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "engine/scenes/direct_shear.h"
#include "engine/scenes/specimen.h"

namespace {

using namespace graindem;  // NOLINT

double CpuNow() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

SpecimenOptions SmallSpecimen(std::uint64_t seed) {
  SpecimenOptions o;
  o.count = 400;
  o.sizes.basis = SizeBasis::kByNumber;  // as measured in docs/performance.md
  o.box_x_m = o.box_y_m = 10e-3;
  o.height_m = 30e-3;
  o.rayleigh_fraction = 0.2;
  o.consolidation.wall_speed_m_s = 0.2;
  o.consolidation.target_stress_pa = 50e3;
  o.consolidation.max_time_s = 0.5;
  o.seed = seed;
  return o;
}

struct Setting {
  double fraction, velocity;
};

struct Outcome {
  double peak = 0.0, residual = 0.0, seconds = 0.0, inertial = 0.0;
  bool ok = false;
};

Outcome Shear(const Specimen& sp, const Setting& s) {
  DirectShearOptions d;
  d.shear_velocity_m_s = s.velocity;
  d.rayleigh_fraction = s.fraction;
  d.sample_interval_ratio = 0.005;
  d.keep_force_chains = false;
  d.snapshot_ratios = {};
  d.peak_snapshot = false;
  Outcome o;
  const double t0 = CpuNow();
  auto r = RunDirectShear(sp, d);
  o.seconds = CpuNow() - t0;
  if (!r.ok()) {
    std::fprintf(stderr, "shear failed: %s\n", r.status().message().c_str());
    return o;
  }
  o.ok = true;
  o.peak = r->peak_shear_stress_pa / r->normal_stress_target_pa;
  o.residual = r->residual_shear_stress_pa / r->normal_stress_target_pa;
  double inertial = 0.0;
  for (const ShearSample& x : r->series) inertial += x.inertial_number;
  o.inertial = inertial / static_cast<double>(std::max<size_t>(1, r->series.size()));
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  int specimens = 3;
  bool quick = false;
  std::vector<Setting> custom;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--specimens" && a + 1 < argc) specimens = std::atoi(argv[++a]);
    if (arg == "--quick") quick = true;
    if (arg == "--settings" && a + 1 < argc) {
      std::string list = argv[++a];
      size_t pos = 0;
      while (pos < list.size()) {
        const size_t end = std::min(list.find(',', pos), list.size());
        const std::string item = list.substr(pos, end - pos);
        const size_t colon = item.find(':');
        if (colon != std::string::npos) {
          custom.push_back({std::atof(item.substr(0, colon).c_str()),
                            std::atof(item.substr(colon + 1).c_str())});
        }
        pos = end + 1;
      }
    }
  }
  omp_set_num_threads(1);
  // Reference first: the smallest step and the slowest shear of the sweep.
  const Setting reference{0.05, quick ? 0.02 : 0.01};
  std::vector<Setting> settings = {{0.1, 0.01}, {0.2, 0.01}, {0.3, 0.01},
                                   {0.1, 0.04}, {0.1, 0.16}, {0.2, 0.16}};
  if (quick) settings = {{0.1, 0.02}, {0.2, 0.02}, {0.1, 0.08}};
  if (!custom.empty()) settings = custom;
  std::vector<Specimen> samples;
  for (int k = 0; k < specimens; ++k) {
    auto sp = MakeSpecimen(SmallSpecimen(static_cast<std::uint64_t>(k + 1)));
    if (!sp.ok()) {
      std::fprintf(stderr, "specimen: %s\n", sp.status().message().c_str());
      return 1;
    }
    samples.push_back(std::move(sp.value()));
  }
  std::vector<Outcome> ref;
  double ref_seconds = 0.0, ref_peak = 0.0, ref_residual = 0.0;
  for (const Specimen& sp : samples) {
    ref.push_back(Shear(sp, reference));
    ref_seconds += ref.back().seconds / specimens;
    ref_peak += ref.back().peak / specimens;
    ref_residual += ref.back().residual / specimens;
  }
  std::printf("## Direct shear knobs (400 spheres, 10 mm box, 50 kPa, mu = 0.4; %d specimens; "
              "one thread, CPU time per test)\n\nreference t/t_R = %.2f, v = %.3f m/s: peak "
              "tau/sigma = %.3f, residual %.3f, %.1f s\n\n| t/t_R | shear velocity [m/s] | mean "
              "inertial number | CPU time [s] | time / reference | peak tau/sigma - reference "
              "(± s.e.) | residual - reference (± s.e.) |\n|---|---|---|---|---|---|---|\n",
              specimens, reference.fraction, reference.velocity, ref_peak, ref_residual, ref_seconds);
  std::fflush(stdout);
  for (const Setting& s : settings) {
    double dp = 0.0, dr = 0.0, dp2 = 0.0, dr2 = 0.0, seconds = 0.0, inertial = 0.0;
    for (size_t k = 0; k < samples.size(); ++k) {
      const Outcome o = Shear(samples[k], s);
      const double p = o.peak - ref[k].peak, r = o.residual - ref[k].residual;
      dp += p / specimens;
      dr += r / specimens;
      dp2 += p * p / specimens;
      dr2 += r * r / specimens;
      seconds += o.seconds / specimens;
      inertial += o.inertial / specimens;
    }
    const double n = specimens;
    const double se_p = n > 1 ? std::sqrt(std::max(0.0, dp2 - dp * dp) / (n - 1)) : 0.0;
    const double se_r = n > 1 ? std::sqrt(std::max(0.0, dr2 - dr * dr) / (n - 1)) : 0.0;
    std::printf("| %.2f | %.3f | %.1e | %.1f | %.2f | %+.3f ± %.3f | %+.3f ± %.3f |\n", s.fraction,
                s.velocity, inertial, seconds, seconds / ref_seconds, dp, se_p, dr, se_r);
    std::fflush(stdout);
  }
  return 0;
}
