// The sphere direct shear campaign of bench_direct_shear_campaign in graindem and in LIGGGHTS 3.8
// on the identical grains, side by side (docs/validation-liggghts.md). One loose sample (graindem's
// insertion), consolidated to each σn by graindem and by LIGGGHTS (liggghts::ConsolidateSample);
// graindem's specimens are sheared by graindem (RunDirectShear) and by LIGGGHTS, LIGGGHTS' own
// specimens by LIGGGHTS (tests/support/liggghts_shear.h: the same box of mesh walls,
// wings, wall friction, servo target and gain, shear velocity and time step). Both series are
// read with the same code (SummarizeShearSeries: peak = 1 % moving average, residual = mean over
// shear ratios ≥ 15 %) and fitted with the same Mohr–Coulomb code.
//
// Flags (defaults = docs/validation.md's default run): --box_mm 15, --count 770 (0 → --mass_g),
// --mass_g 18.29, --basis mass|number (the engine's default by mass; docs/validation.md's 15 mm
// run is by number), --velocity_mm_s 20, --fraction 0.2 (time step / Rayleigh
// time), --wall_friction 0, --friction 0.4, --servo_gain 0.3, --stresses_kpa 25,50,75,100,
// --seed 1, --threads (graindem OpenMP threads), --ranks 1 (LIGGGHTS MPI ranks), --work_dir
// (LIGGGHTS input and output files, default /tmp/liggghts_shear_campaign),
// --liggghts_consolidation 1 (0: LIGGGHTS shears graindem's specimens only; 1: it also
// consolidates the same loose sample itself and shears its own specimens, so void ratios are
// compared too), --shear_graindem_specimens 1 (0: LIGGGHTS does not shear graindem's specimens).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_flags.h"
#include "engine/analysis/mohr_coulomb.h"
#include "engine/scenes/campaign.h"
#include "tests/support/liggghts_driver.h"
#include "tests/support/liggghts_shear.h"

using namespace graindem;

namespace {

struct Row {
  double sigma_pa = 0.0, e0 = 0.0, peak_pa = 0.0, peak_ratio = 0.0, residual_pa = 0.0;
  double max_dilation = 0.0, sn_rms = 0.0, fixed_peak_pa = 0.0, wall_s = 0.0;
};

Row MakeRow(double sigma, double e0, const ShearResult& r, double wall) {
  Row row;
  row.sigma_pa = sigma;
  row.e0 = e0;
  row.peak_pa = r.peak_shear_stress_pa;
  row.peak_ratio = r.peak_shear_ratio;
  row.residual_pa = r.residual_shear_stress_pa;
  row.max_dilation = r.max_dilation;
  row.sn_rms = r.normal_stress_rms_deviation;
  std::vector<ShearSample> fixed = r.series;
  for (ShearSample& p : fixed) p.shear_stress_pa = p.shear_stress_fixed_nominal_pa;
  row.fixed_peak_pa =
      PickPeak(fixed, r.options.peak_window_ratio, r.options.sample_interval_ratio).peak_pa;
  row.wall_s = wall;
  return row;
}

MohrCoulombFit Fit(const std::vector<Row>& rows, bool residual, MohrCoulombIntercept i) {
  std::vector<double> x, y;
  for (const Row& r : rows) {
    x.push_back(r.sigma_pa);
    y.push_back(residual ? r.residual_pa : r.peak_pa);
  }
  auto f = FitMohrCoulomb(x, y, i);
  return f.ok() ? f.value() : MohrCoulombFit{};
}

void PrintTable(const char* code, const std::vector<Row>& rows, double total_wall) {
  std::printf("\n%s\n", code);
  std::printf("%10s %8s %10s %9s %10s %11s %9s %12s %9s\n", "sigma_n", "e0", "peak tau",
              "peak at", "resid tau", "max dilat.", "sn rms", "fixed peak", "wall");
  std::printf("%10s %8s %10s %9s %10s %11s %9s %12s %9s\n", "[kPa]", "[-]", "[kPa]", "[%]",
              "[kPa]", "[%]", "[%]", "[kPa]", "[s]");
  for (const Row& r : rows) {
    std::printf("%10.1f %8.4f %10.2f %9.1f %10.2f %11.2f %9.2f %12.2f %9.1f\n", r.sigma_pa / 1e3,
                r.e0, r.peak_pa / 1e3, 100.0 * r.peak_ratio, r.residual_pa / 1e3,
                100.0 * r.max_dilation, 100.0 * r.sn_rms, r.fixed_peak_pa / 1e3, r.wall_s);
  }
  const auto free_line = MohrCoulombIntercept::kFree, origin = MohrCoulombIntercept::kThroughOrigin;
  const MohrCoulombFit pf = Fit(rows, false, free_line), rf = Fit(rows, true, free_line);
  const MohrCoulombFit po = Fit(rows, false, origin), ro = Fit(rows, true, origin);
  std::printf("Mohr-Coulomb, free intercept: peak phi = %.2f deg (c = %.2f kPa, R^2 = %.4f), "
              "residual phi = %.2f deg (c = %.2f kPa, R^2 = %.4f)\n",
              pf.friction_angle_deg, pf.cohesion_pa / 1e3, pf.r_squared, rf.friction_angle_deg,
              rf.cohesion_pa / 1e3, rf.r_squared);
  std::printf("Mohr-Coulomb, through origin: peak phi = %.2f deg (R^2 = %.4f), residual phi = "
              "%.2f deg (R^2 = %.4f)\n",
              po.friction_angle_deg, po.r_squared, ro.friction_angle_deg, ro.r_squared);
  std::printf("wall time %.1f s\n", total_wall);
}

}  // namespace

int main(int argc, char** argv) {
  double box_mm = 15.0, velocity_mm_s = 20.0, fraction = 0.2, mass_g = 18.29;
  double wall_friction = 0.0, friction = 0.4, servo_gain = 0.3;
  std::vector<double> stresses_kpa = {25, 50, 75, 100};
  int count = 770, threads = 0, ranks = 1, liggghts_consolidation = 1,
      shear_graindem_specimens = 1;
  unsigned long seed = 1;
  std::string basis = "mass", work_dir = "/tmp/liggghts_shear_campaign";
  for (int k = 1; k + 1 < argc; k += 2) {
    const char* f = argv[k];
    const char* v = argv[k + 1];
    if (!std::strcmp(f, "--box_mm")) box_mm = std::atof(v);
    else if (!std::strcmp(f, "--count")) count = std::atoi(v);
    else if (!std::strcmp(f, "--mass_g")) mass_g = std::atof(v);
    else if (!std::strcmp(f, "--basis")) basis = v;
    else if (!std::strcmp(f, "--velocity_mm_s")) velocity_mm_s = std::atof(v);
    else if (!std::strcmp(f, "--fraction")) fraction = std::atof(v);
    else if (!std::strcmp(f, "--wall_friction")) wall_friction = std::atof(v);
    else if (!std::strcmp(f, "--friction")) friction = std::atof(v);
    else if (!std::strcmp(f, "--servo_gain")) servo_gain = std::atof(v);
    else if (!std::strcmp(f, "--stresses_kpa")) stresses_kpa = bench::ParseDoubleList(v);
    else if (!std::strcmp(f, "--seed")) seed = std::strtoul(v, nullptr, 10);
    else if (!std::strcmp(f, "--threads")) threads = std::atoi(v);
    else if (!std::strcmp(f, "--ranks")) ranks = std::atoi(v);
    else if (!std::strcmp(f, "--liggghts_consolidation")) liggghts_consolidation = std::atoi(v);
    else if (!std::strcmp(f, "--shear_graindem_specimens")) shear_graindem_specimens = std::atoi(v);
    else if (!std::strcmp(f, "--work_dir")) work_dir = v;
    else {
      std::fprintf(stderr, "unknown flag %s\n", f);
      return 2;
    }
  }
  if (!liggghts::Available()) {
    std::fprintf(stderr, "error: no `liggghts` on PATH (Debian package liggghts)\n");
    return 1;
  }
  if (threads > 0) omp_set_num_threads(threads);
  CampaignOptions c;
  SpecimenOptions& s = c.specimen;
  s.box_x_m = s.box_y_m = box_mm * 1e-3;
  s.height_m = 2.4 * box_mm * 1e-3;
  s.count = count;
  s.total_mass_kg = mass_g * 1e-3;
  s.seed = seed;
  s.rayleigh_fraction = fraction;
  s.consolidation.wall_speed_m_s = 0.1;
  s.consolidation.max_time_s = 2.0;
  if (basis == "mass") s.sizes.basis = SizeBasis::kByMass;
  else if (basis == "number") s.sizes.basis = SizeBasis::kByNumber;
  else {
    std::fprintf(stderr, "--basis %s: allowed number, mass\n", basis.c_str());
    return 2;
  }
  c.shear.shear_velocity_m_s = velocity_mm_s * 1e-3;
  c.shear.rayleigh_fraction = fraction;
  c.shear.wall_friction = wall_friction;
  c.shear.friction = friction;
  c.shear.servo.gain_fraction = servo_gain;
  c.shear.keep_force_chains = false;
  c.normal_stresses_pa.clear();
  for (double k : stresses_kpa) c.normal_stresses_pa.push_back(k * 1e3);
  if (Status st = ValidateCampaignOptions(c); !st.ok()) {
    std::fprintf(stderr, "error: %s\n", st.message().c_str());
    return 2;
  }
  std::printf("direct shear campaign, graindem and LIGGGHTS 3.8: box %.1f mm x %.1f mm, %s "
              "(sizes 1-2 mm by %s), v = %.1f mm/s, dt = %.2f t_R, particle friction %.2f, wall "
              "friction %.2f, consolidation friction 0 (graindem), servo gain %.2f, v_max %.3f "
              "m/s, seed %lu, graindem %d threads, LIGGGHTS %d ranks\n",
              box_mm, box_mm,
              count > 0 ? (std::to_string(count) + " spheres").c_str()
                        : (std::to_string(mass_g) + " g").c_str(),
              basis.c_str(), velocity_mm_s, fraction, friction, wall_friction, servo_gain,
              c.shear.servo.max_speed_m_s, seed, omp_get_max_threads(), ranks);
  std::printf("conventions (both codes): tau = x-force of the grains on the moving (lower) "
              "half's walls / nominal area Lx Ly; sigma_n = top platen force / nominal area; "
              "dilation = (h - h0) / h0 from the top platen; peak = largest %.0f %% centred "
              "moving average of the %.1f %% interval averages; residual = mean tau over shear "
              "ratios >= %.0f %%; e0 = A h / V_s - 1 of the consolidated specimen\n",
              100.0 * c.shear.peak_window_ratio, 100.0 * c.shear.sample_interval_ratio,
              100.0 * c.shear.residual_from_ratio);
  std::printf("walls: graindem bottom/top infinite planes, side walls and wings finite plates; "
              "LIGGGHTS all mesh walls (bottom/top platens 2 r_max wider than the box); servo: "
              "graindem v = a F_err / (k_w dt), k_w every 10 steps; LIGGGHTS "
              "mesh/surface/stress/servo, kp = a F / (k_w dt v_max), k_w at the start\n");
  std::fflush(stdout);

  const auto t0 = std::chrono::steady_clock::now();
  StatusOr<LooseSample> sample = InsertLooseSample(c.specimen);
  if (!sample.ok()) {
    std::fprintf(stderr, "error: %s\n", sample.status().message().c_str());
    return 1;
  }
  std::vector<Row> ours, theirs, own;
  double our_wall = 0.0, their_wall = 0.0, own_wall = 0.0;
  for (size_t k = 0; k < c.normal_stresses_pa.size(); ++k) {
    const double sn = c.normal_stresses_pa[k];
    StatusOr<Specimen> sp = ConsolidateSpecimen(sample.value(), CampaignSpecimenOptions(c, k));
    if (!sp.ok()) {
      std::fprintf(stderr, "error: %s\n", sp.status().message().c_str());
      return 1;
    }
    StatusOr<ShearResult> g = RunDirectShear(sp.value(), CampaignShearOptions(c, k));
    if (!g.ok()) {
      std::fprintf(stderr, "error: %s\n", g.status().message().c_str());
      return 1;
    }
    const double g_wall = sp->run.wall_seconds + g->wall_seconds;
    our_wall += g_wall;
    ours.push_back(MakeRow(sn, sp->state.void_ratio, g.value(), g_wall));
    std::printf("  graindem %.0f kPa: e0 %.4f, consolidation %.1f s, shear %.1f s (%lld steps of "
                "%.3e s), peak %.2f kPa at %.1f %%, residual %.2f kPa\n",
                sn / 1e3, sp->state.void_ratio, sp->run.wall_seconds, g->wall_seconds,
                static_cast<long long>(g->steps), g->time_step_s,
                g->peak_shear_stress_pa / 1e3, 100.0 * g->peak_shear_ratio,
                g->residual_shear_stress_pa / 1e3);
    std::fflush(stdout);

    liggghts::ShearBoxOptions lo;
    lo.work_dir = work_dir + "/sigma_" + std::to_string(static_cast<int>(std::lround(sn / 1e3)));
    lo.shear = CampaignShearOptions(c, k);
    lo.shear.shear_velocity_m_s = g->options.shear_velocity_m_s;
    lo.time_step = g->time_step_s;
    lo.mpi_ranks = ranks;
    if (shear_graindem_specimens) {
      StatusOr<liggghts::ShearBoxRun> l = liggghts::RunDirectShear(sp.value(), lo);
      if (!l.ok()) {
        std::fprintf(stderr, "error: %s\n", l.status().message().c_str());
        return 1;
      }
      their_wall += l->result.wall_seconds;
      theirs.push_back(MakeRow(sn, sp->state.void_ratio, l->result, l->result.wall_seconds));
      std::printf("  LIGGGHTS %.0f kPa: shear %.1f s (loop %.1f s, %lld steps), k_w %.3e N/m -> "
                  "kp %.2f, lost atoms %lld, peak %.2f kPa at %.1f %%, residual %.2f kPa\n",
                  sn / 1e3, l->result.wall_seconds, l->loop_seconds,
                  static_cast<long long>(l->result.steps), l->wall_stiffness_n_m, l->servo_kp,
                  l->lost_atoms, l->result.peak_shear_stress_pa / 1e3,
                  100.0 * l->result.peak_shear_ratio, l->result.residual_shear_stress_pa / 1e3);
      std::fflush(stdout);
    }
    if (!liggghts_consolidation) continue;

    // LIGGGHTS from the loose sample: its own consolidation, then its shear.
    liggghts::ConsolidationRunOptions co;
    co.work_dir = lo.work_dir + "_consolidation";
    co.specimen = CampaignSpecimenOptions(c, k);
    co.time_step = sp->run.time_step_s;
    co.mpi_ranks = ranks;
    StatusOr<liggghts::ConsolidationRun> lc = liggghts::ConsolidateSample(sample.value(), co);
    if (!lc.ok()) {
      std::fprintf(stderr, "error: %s\n", lc.status().message().c_str());
      return 1;
    }
    std::printf("  LIGGGHTS %.0f kPa consolidation: e0 %.4f (graindem %.4f), approach %.4f s + "
                "servo %.4f s simulated (graindem %.4f + %.4f s), top %.2f kPa, bottom %.2f kPa, "
                "E_k %.2e J (U_est %.2e J), equilibrium %s, kp %.2f, %.1f s wall\n",
                sn / 1e3, lc->specimen.state.void_ratio, sp->state.void_ratio,
                lc->approach_time_s, lc->servo_time_s, sp->run.approach_time_s,
                sp->run.servo_time_s, lc->specimen.state.top_stress_pa / 1e3,
                lc->specimen.state.bottom_stress_pa / 1e3, lc->kinetic_energy_j,
                lc->elastic_energy_estimate_j, lc->specimen.state.equilibrium ? "yes" : "no",
                lc->servo_kp, lc->wall_seconds);
    std::fflush(stdout);
    lo.work_dir += "_own";
    StatusOr<liggghts::ShearBoxRun> l2 = liggghts::RunDirectShear(lc->specimen, lo);
    if (!l2.ok()) {
      std::fprintf(stderr, "error: %s\n", l2.status().message().c_str());
      return 1;
    }
    const double own_test_wall = lc->wall_seconds + l2->result.wall_seconds;
    own_wall += own_test_wall;
    own.push_back(MakeRow(sn, lc->specimen.state.void_ratio, l2->result, own_test_wall));
    std::printf("  LIGGGHTS %.0f kPa shear of its own specimen: %.1f s, lost atoms %lld, peak "
                "%.2f kPa at %.1f %%, residual %.2f kPa\n",
                sn / 1e3, l2->result.wall_seconds, l2->lost_atoms,
                l2->result.peak_shear_stress_pa / 1e3, 100.0 * l2->result.peak_shear_ratio,
                l2->result.residual_shear_stress_pa / 1e3);
    std::fflush(stdout);
  }
  std::printf("\n%lld spheres, one loose sample (graindem's insertion)\n",
              static_cast<long long>(sample->bodies.size()));
  PrintTable("graindem (consolidation + shear)", ours, our_wall);
  if (!own.empty()) {
    PrintTable("LIGGGHTS 3.8 (consolidation of the same loose sample + shear)", own, own_wall);
  }
  if (!theirs.empty()) {
    PrintTable("LIGGGHTS 3.8 (shear of graindem's specimens: e0 identical by construction)",
               theirs, their_wall);
  }
  const auto free_line = MohrCoulombIntercept::kFree, origin = MohrCoulombIntercept::kThroughOrigin;
  auto difference = [&](const char* what, const std::vector<Row>& rows) {
    if (rows.empty()) return;
    double de = 0.0;
    for (size_t k = 0; k < rows.size(); ++k) de = std::max(de, std::abs(rows[k].e0 - ours[k].e0));
    std::printf("difference LIGGGHTS (%s) - graindem: peak phi %+.2f deg, residual phi %+.2f deg "
                "(free intercept); through origin %+.2f / %+.2f deg; largest |e0 difference| "
                "%.4f\n",
                what,
                Fit(rows, false, free_line).friction_angle_deg -
                    Fit(ours, false, free_line).friction_angle_deg,
                Fit(rows, true, free_line).friction_angle_deg -
                    Fit(ours, true, free_line).friction_angle_deg,
                Fit(rows, false, origin).friction_angle_deg -
                    Fit(ours, false, origin).friction_angle_deg,
                Fit(rows, true, origin).friction_angle_deg -
                    Fit(ours, true, origin).friction_angle_deg,
                de);
  };
  std::printf("\n");
  difference("own consolidation", own);
  difference("graindem's specimens", theirs);
  std::printf("total wall time %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}
