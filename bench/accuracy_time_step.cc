// Run time against error for the time step (docs/performance.md, "Run time against error").
//
// For time-step fractions 0.05 … 0.5 of the Rayleigh time, side by side in one run:
//   - restitution error: head-on impacts of two 1 mm paper-material spheres (e = 0.3 and 0.9,
//     0.1 / 1 / 10 m/s), RMS over 8 phases of first touch within a step, relative to the same
//     impact at 0.005 t_R (the converged reference, measured in this run);
//   - energy error: a closed box of 512 elastic spheres (e = 1, μ = 0), largest |E(t) − E0| / E0
//     over the same simulated time for every fraction, with the CPU time of that run (median of 3).
// Writes docs/figures/accuracy_time_step.{dat,gp} and renders .svg with gnuplot when present;
// prints a Pareto table (markdown).
//   --long: also the long variants: 1e6 steps of the elastic box and of a resting bed at 0.1 t_R.
//   --figures DIR (default docs/figures under the source tree)
#include <omp.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/stability/stability_scenes.h"

namespace {

using namespace graindem;             // NOLINT
using namespace graindem::stability;  // NOLINT

struct Row {
  double fraction = 0.0;
  double restitution_rms = 0.0, restitution_max = 0.0;
  double rms_low = 0.0, rms_high = 0.0;  // e = 0.3 and e = 0.9 cases
  double energy_error = 0.0;
  double wall_seconds = 0.0;  // elastic box run, the same simulated time for every fraction
  bool ok = true;
};

// CPU time of this thread [s]: the runs are single-threaded, and on a machine shared with other
// builds the thread's CPU time is far steadier than wall time.
double CpuNow() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct GasRun {
  double worst = 0.0;
  double final_error = 0.0;
  double seconds = 0.0;
  bool ok = true;
};

// The energy error is sampled every `sample_every` steps in one run; the CPU time is that of a
// second run of the same steps without sampling (sampling would pollute the caches).
GasRun RunGas(double fraction, double simulated_time, int sample_every) {
  BoxOptions b;
  b.per_side = 8;
  b.spacing = 2.1e-3;
  b.radius_ratio = 1.3;
  b.rayleigh_fraction = fraction;
  GasRun out;
  {
    World gas = BoxOfSpheres(b);
    const double e0 = TotalEnergy(gas);
    const auto steps = static_cast<std::int64_t>(simulated_time / gas.time_step());
    for (std::int64_t s = 0; s < steps; ++s) {
      if (!gas.Step().ok()) {
        out.ok = false;
        break;
      }
      if (s % sample_every == 0) out.worst = std::max(out.worst, std::abs(TotalEnergy(gas) / e0 - 1.0));
    }
    out.final_error = TotalEnergy(gas) / e0 - 1.0;
  }
  World gas = BoxOfSpheres(b);
  const auto steps = static_cast<std::int64_t>(simulated_time / gas.time_step());
  const double start = CpuNow();
  for (std::int64_t s = 0; s < steps; ++s) {
    if (!gas.Step().ok()) break;
  }
  out.seconds = CpuNow() - start;
  return out;
}

void LongVariants() {
  std::printf("\n## Long variants (0.1 t_R, 1e6 steps)\n\n");
  {
    BoxOptions b;
    b.per_side = 4;
    b.spacing = 2.1e-3;
    b.radius_ratio = 1.3;
    World gas = BoxOfSpheres(b);
    const double e0 = TotalEnergy(gas);
    double worst = 0.0, first = 0.0, last = 0.0;
    const std::int64_t steps = 1000000;
    const double start = CpuNow();
    for (std::int64_t s = 0; s < steps; ++s) {
      if (Status st = gas.Step(); !st.ok()) {
        std::printf("elastic box failed: %s\n", st.message().c_str());
        return;
      }
      if (s % 100) continue;
      const double err = TotalEnergy(gas) / e0 - 1.0;
      worst = std::max(worst, std::abs(err));
      if (s < steps / 10) first += err / (steps / 1000.0);
      if (s >= steps - steps / 10) last += err / (steps / 1000.0);
    }
    std::printf("elastic box, 64 spheres, e = 1, mu = 0: max |dE|/E0 = %.3e, mean error first "
                "10%% %.3e, last 10%% %.3e (drift %.3e), %.1f s CPU\n",
                worst, first, last, last - first, CpuNow() - start);
  }
  {
    // The scene of RestingBed.ASettledBedStaysAtRestWithoutEnergyCreep, at 0.1 t_R.
    BoxOptions b;
    b.material = Paper(0.3, 0.4);
    b.per_side = 4;
    b.spacing = 2.02e-3;
    b.speed = 0.05;
    b.radius_ratio = 1.5;
    b.gravity = Vec3(0, 0, -9.81);
    b.rolling_friction = 0.1;
    b.rayleigh_fraction = 0.1;
    World bed = BoxOfSpheres(b);
    if (!RunSteps(bed, 100000).ok()) {
      std::printf("resting bed failed to settle\n");
      return;
    }
    double mass = 0.0;
    for (double m : bed.bodies().mass) mass += m;
    const std::vector<Vec3> settled = bed.bodies().position;
    const double scale = mass * 9.81 * 1e-3;
    double pe0 = 0.0;
    for (Index i = 0; i < bed.bodies().size(); ++i) pe0 += bed.bodies().mass[i] * 9.81 * bed.bodies().position[i].z();
    std::printf("resting bed, 64 spheres (e = 0.3, mu = 0.4, mu_r = 0.1), after settling: kinetic "
                "energy / (M g r) per 1e5 steps:\n");
    const double start = CpuNow();
    for (int block = 0; block < 10; ++block) {
      double ke_max = 0.0;
      for (int s = 0; s < 100000; ++s) {
        if (Status st = bed.Step(); !st.ok()) {
          std::printf("resting bed failed: %s\n", st.message().c_str());
          return;
        }
        ke_max = std::max(ke_max, bed.TranslationalKineticEnergy() + bed.RotationalKineticEnergy());
      }
      std::printf("  steps %7d-%7d: max KE/(M g r) = %.3e\n", block * 100000, (block + 1) * 100000,
                  ke_max / scale);
    }
    double moved = 0.0;
    for (Index i = 0; i < bed.bodies().size(); ++i) {
      moved = std::max(moved, (bed.bodies().position[i] - settled[i]).norm());
    }
    double pe = 0.0, carried = 0.0;
    for (Index i = 0; i < bed.bodies().size(); ++i) pe += bed.bodies().mass[i] * 9.81 * bed.bodies().position[i].z();
    for (const Vec3& f : bed.wall_forces()) carried -= f.z();
    std::printf("  largest displacement over 1e6 steps: %.3e m (smallest radius 6.7e-4 m); change of "
                "potential energy / (M g r) = %.3e; wall forces / weight - 1 = %.3e; %.1f s CPU\n",
                moved, (pe - pe0) / scale, carried / (mass * 9.81) - 1.0, CpuNow() - start);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool long_variants = false;
  std::string figures = std::string(GRAINDEM_SOURCE_DIR) + "/docs/figures";
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--long") long_variants = true;
    if (arg == "--figures" && a + 1 < argc) figures = argv[++a];
  }
  omp_set_num_threads(1);
  const std::vector<double> fractions = {0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5};
  const double reference_fraction = 0.005;
  const int phases = 8;
  struct Case {
    double e, v;
  };
  const std::vector<Case> cases = {{0.3, 0.1}, {0.3, 1.0}, {0.3, 10.0},
                                   {0.9, 0.1}, {0.9, 1.0}, {0.9, 10.0}};
  std::vector<double> reference;
  for (const Case& c : cases) {
    ImpactOptions o;
    o.material = Paper(c.e, 0.0);
    o.normal_speed = c.v;
    o.rayleigh_fraction = reference_fraction;
    reference.push_back(BinaryImpact(o).restitution);
    std::printf("reference restitution (0.005 t_R) e_in = %.1f, %5.1f m/s: %.5f\n", c.e, c.v,
                reference.back());
  }
  const double simulated = 3000 * BoxOfSpheres(BoxOptions{}).time_step();  // 3000 steps of 0.1 t_R
  const GasRun gas_reference = RunGas(reference_fraction, simulated, 20);
  std::printf("elastic box at 0.005 t_R: max |dE|/E0 = %.2e over %.3e s\n", gas_reference.worst,
              simulated);

  std::vector<Row> rows;
  for (double f : fractions) {
    Row row;
    row.fraction = f;
    double sq = 0.0, sq_low = 0.0, sq_high = 0.0;
    int n = 0;
    for (size_t c = 0; c < cases.size(); ++c) {
      for (int k = 0; k < phases; ++k) {
        ImpactOptions o;
        o.material = Paper(cases[c].e, 0.0);
        o.normal_speed = cases[c].v;
        o.rayleigh_fraction = f;
        o.gap_phase = (k + 0.5) / phases;
        const ImpactResult r = BinaryImpact(o);
        if (!r.status.ok()) row.ok = false;
        const double err = r.restitution / reference[c] - 1.0;
        sq += err * err;
        (cases[c].e < 0.5 ? sq_low : sq_high) += err * err;
        row.restitution_max = std::max(row.restitution_max, std::abs(err));
        ++n;
      }
    }
    row.restitution_rms = std::sqrt(sq / n);
    row.rms_low = std::sqrt(2.0 * sq_low / n);
    row.rms_high = std::sqrt(2.0 * sq_high / n);
    // Same simulated time; the energy is sampled every ~0.5 t_R (its cost is not timed).
    // Median wall time of three runs.
    std::vector<double> times;
    for (int rep = 0; rep < 3; ++rep) {
      const GasRun g = RunGas(f, simulated, std::max(1, static_cast<int>(0.5 / f)));
      row.energy_error = g.worst;
      row.ok = row.ok && g.ok;
      times.push_back(g.seconds);
    }
    std::sort(times.begin(), times.end());
    row.wall_seconds = times[1];
    rows.push_back(row);
  }
  const double base = rows[2].wall_seconds;  // 0.1 t_R
  std::printf("\n## Time step: run time against error (one thread; CPU time of the 512-sphere "
              "elastic box for %.3e s simulated, median of 3)\n\n",
              simulated);
  std::printf("| t/t_R | CPU time [s] | time / time(0.1 t_R) | restitution error RMS | RMS "
              "e = 0.3 | RMS e = 0.9 | max | energy error (e = 1) | Pareto |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < rows.size(); ++i) {
    // Pareto: no other row is both cheaper and more accurate in both errors.
    bool dominated = false;
    for (size_t j = 0; j < rows.size(); ++j) {
      if (j == i) continue;
      if (rows[j].wall_seconds <= rows[i].wall_seconds &&
          rows[j].restitution_rms <= rows[i].restitution_rms &&
          rows[j].energy_error <= rows[i].energy_error) {
        dominated = true;
      }
    }
    std::printf("| %.3f | %.3f | %.2f | %.2e | %.2e | %.2e | %.2e | %.2e | %s |\n",
                rows[i].fraction, rows[i].wall_seconds, rows[i].wall_seconds / base,
                rows[i].restitution_rms, rows[i].rms_low, rows[i].rms_high, rows[i].restitution_max, rows[i].energy_error,
                !rows[i].ok ? "failed" : dominated ? "" : "yes");
  }

  const std::string dat = figures + "/accuracy_time_step.dat";
  if (FILE* f = std::fopen((dat + ".tmp").c_str(), "w")) {
    std::fprintf(f, "# fraction wall_s restitution_rms restitution_max energy_error\n");
    for (const Row& r : rows) {
      std::fprintf(f, "%.4f %.6e %.6e %.6e %.6e\n", r.fraction, r.wall_seconds, r.restitution_rms,
                   r.restitution_max, r.energy_error);
    }
    std::fclose(f);
    std::rename((dat + ".tmp").c_str(), dat.c_str());
    const std::string gp = figures + "/accuracy_time_step.gp";
    if (FILE* g = std::fopen((gp + ".tmp").c_str(), "w")) {
      std::fprintf(g,
                   "set terminal svg size 900,380 dynamic font 'sans,11'\n"
                   "set output 'accuracy_time_step.svg'\n"
                   "set multiplot layout 1,2\n"
                   "set logscale xy\nset grid\nset key top left\nset format y '%%.0e'\n"
                   "set xlabel 'time step / Rayleigh time'\nset ylabel 'relative error'\n"
                   "set title 'Error against time step'\n"
                   "plot 'accuracy_time_step.dat' u 1:3 w lp pt 7 t 'restitution (RMS)', \\\n"
                   "     '' u 1:4 w lp pt 6 t 'restitution (max)', \\\n"
                   "     '' u 1:5 w lp pt 5 t 'energy, e = 1 gas (max)'\n"
                   "set xlabel 'CPU time [s] (512-sphere gas, same simulated time)'\nset key bottom left\n"
                   "set title 'Error against run time'\n"
                   "plot 'accuracy_time_step.dat' u 2:3 w lp pt 7 t 'restitution (RMS)', \\\n"
                   "     '' u 2:5 w lp pt 5 t 'energy (max)'\n"
                   "unset multiplot\n");
      std::fclose(g);
      std::rename((gp + ".tmp").c_str(), gp.c_str());
      const std::string cmd = "cd '" + figures + "' && gnuplot accuracy_time_step.gp";
      if (std::system(cmd.c_str()) != 0) std::printf("gnuplot failed (figure not rendered)\n");
    }
  } else {
    std::printf("cannot write %s\n", dat.c_str());
  }
  if (long_variants) LongVariants();
  return 0;
}
