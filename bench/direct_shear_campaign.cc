// The paper's direct shear campaign (§5.1, Fig. 8–10): one loose sample consolidated to 25, 50,
// 75 and 100 kPa, each sheared to 20%; peak and residual friction angles (Mohr–Coulomb) next to
// the paper's, void ratios per σn, wall time. Results: docs/validation.md.
//
// Reduced cost (defaults; each a flag):
//   --box_mm 15          box width (paper 25 mm); specimen height/width kept ≈ the paper's 0.7
//   --count 770          spheres (paper: 18.29 g ≈ 6500 spheres); --count 0 uses --mass_g
//   --velocity_mm_s 20   shear velocity (paper 1 mm/s); the printed inertial number shows the
//                        test stays quasi-static (I < 1e-3 averaged over the height);
//                        --inertial_number I instead shears each specimen at the velocity of
//                        that inertial number (as the accuracy presets; docs/direct-shear.md)
//   --fraction 0.2       time step / Rayleigh time (paper 0.1); clumps step on the contact rule
//                        (the default `auto`), --contact_fraction (time step / t_crit, 0 → 0.1)
// Variants (one at a time, docs/validation.md): --wall_friction (default 0, the walls keep the
// consolidation's μ = 0),
// --friction (particles in shear, 0.4), --consolidation_friction (0, paper), --peak_window
// (moving-average width in shear ratio, 0.01), --moving_half lower|upper, --force
// moving|fixed|mean, --area nominal|corrected, --servo_gain (0.3), --stresses_kpa 25,50,75,100.
// Clumps: --templates LIB.h5 (a template library, `graindem templates build … -o LIB.h5`): every
// particle is a template drawn at random, scaled to the drawn equivalent diameter, randomly
// oriented (engine/scenes/template_shape_source.h).
// Size distribution (1–2 mm): --basis mass|number (uniform by mass, the engine's default and
// LIGGGHTS' particledistribution/discrete, or by number; the 15 mm tables of docs/validation.md
// before 2026-12-17 are by number).
// Other flags: --mass_g, --height_mm (insertion box, default 2.4 × box), --threads, --concurrent
// (tests at once, each on threads / concurrent engine threads), --seed,
// --output (campaign HDF5 file), --progress_s (a line per test at most every that many seconds
// of wall time while its stages run; 0, the default: none).
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bench/bench_flags.h"
#include "bench/bench_templates.h"
#include "engine/analysis/mohr_coulomb.h"
#include "engine/io/shear_result.h"
#include "engine/io/template_library.h"
#include "engine/scenes/campaign.h"
#include "engine/scenes/template_shape_source.h"

using namespace graindem;

int main(int argc, char** argv) {
  double box_mm = 15.0, height_mm = 0.0, velocity_mm_s = 20.0, fraction = 0.2, mass_g = 18.29;
  double wall_friction = 0.0, friction = 0.4, consolidation_friction = 0.0, peak_window = 0.01;
  double servo_gain = 0.3, contact_fraction = 0.0, inertial_number = 0.0, progress_s = 0.0;
  std::string moving_half = "lower", force = "moving", area = "nominal", basis = "mass";
  std::vector<double> stresses_kpa = {25, 50, 75, 100};
  int count = 770, threads = 0, concurrent = 1;
  unsigned long seed = 1;
  std::string output, templates;
  double clump_volume_share = 1.0;  // mean clump volume / particle volume over the templates
  for (int k = 1; k + 1 < argc; k += 2) {
    const char* f = argv[k];
    const char* v = argv[k + 1];
    if (!std::strcmp(f, "--box_mm")) box_mm = std::atof(v);
    else if (!std::strcmp(f, "--height_mm")) height_mm = std::atof(v);
    else if (!std::strcmp(f, "--count")) count = std::atoi(v);
    else if (!std::strcmp(f, "--mass_g")) mass_g = std::atof(v);
    else if (!std::strcmp(f, "--velocity_mm_s")) velocity_mm_s = std::atof(v);
    else if (!std::strcmp(f, "--inertial_number")) inertial_number = std::atof(v);
    else if (!std::strcmp(f, "--fraction")) fraction = std::atof(v);
    else if (!std::strcmp(f, "--contact_fraction")) contact_fraction = std::atof(v);
    else if (!std::strcmp(f, "--wall_friction")) wall_friction = std::atof(v);
    else if (!std::strcmp(f, "--friction")) friction = std::atof(v);
    else if (!std::strcmp(f, "--consolidation_friction")) consolidation_friction = std::atof(v);
    else if (!std::strcmp(f, "--peak_window")) peak_window = std::atof(v);
    else if (!std::strcmp(f, "--servo_gain")) servo_gain = std::atof(v);
    else if (!std::strcmp(f, "--moving_half")) moving_half = v;
    else if (!std::strcmp(f, "--force")) force = v;
    else if (!std::strcmp(f, "--area")) area = v;
    else if (!std::strcmp(f, "--basis")) basis = v;
    else if (!std::strcmp(f, "--stresses_kpa")) stresses_kpa = bench::ParseDoubleList(v);
    else if (!std::strcmp(f, "--threads")) threads = std::atoi(v);
    else if (!std::strcmp(f, "--concurrent")) concurrent = std::atoi(v);
    else if (!std::strcmp(f, "--seed")) seed = std::strtoul(v, nullptr, 10);
    else if (!std::strcmp(f, "--output")) output = v;
    else if (!std::strcmp(f, "--progress_s")) progress_s = std::atof(v);
    else if (!std::strcmp(f, "--templates")) templates = v;
    else {
      std::fprintf(stderr, "unknown flag %s\n", f);
      return 2;
    }
  }
  if (threads > 0) omp_set_num_threads(threads);
  CampaignOptions c;
  SpecimenOptions& s = c.specimen;
  s.box_x_m = s.box_y_m = box_mm * 1e-3;
  s.height_m = (height_mm > 0.0 ? height_mm : 2.4 * box_mm) * 1e-3;
  s.count = count;
  s.total_mass_kg = mass_g * 1e-3;
  s.seed = seed;
  if (basis == "number") s.sizes.basis = SizeBasis::kByNumber;
  else if (basis == "mass") s.sizes.basis = SizeBasis::kByMass;
  else {
    std::fprintf(stderr, "--basis %s: allowed number, mass\n", basis.c_str());
    return 2;
  }
  s.rayleigh_fraction = fraction;
  s.consolidation.wall_speed_m_s = 0.1;
  s.consolidation.max_time_s = 2.0;
  c.shear.shear_velocity_m_s = velocity_mm_s * 1e-3;
  c.shear.max_inertial_number = inertial_number;
  c.shear.rayleigh_fraction = fraction;
  s.contact_fraction = c.shear.contact_fraction = contact_fraction;
  if (!templates.empty()) {
    const bench::BenchTemplates lib = bench::LoadTemplatesOrExit(templates);
    size_t members = 0;
    clump_volume_share = 0.0;
    for (const ShapeTemplate& t : lib.library) {
      members += t.spheres.size();
      clump_volume_share +=
          (1.0 + t.accuracy.volume_deviation) / static_cast<double>(lib.library.size());
    }
    s.shape_source = lib.source;
    std::printf("clumps: %zu templates from %s, %.1f member spheres per clump on average, clump "
                "volume %.3f of the particle's on average\n",
                lib.library.size(), templates.c_str(),
                static_cast<double>(members) / static_cast<double>(lib.library.size()),
                clump_volume_share);
  }
  c.shear.wall_friction = wall_friction;
  c.shear.friction = friction;
  c.shear.peak_window_ratio = peak_window;
  c.shear.servo.gain_fraction = servo_gain;
  s.consolidation.friction = consolidation_friction;
  c.normal_stresses_pa.clear();
  for (double k : stresses_kpa) c.normal_stresses_pa.push_back(k * 1e3);
  if (moving_half == "upper") c.shear.moving_half = ShearedHalf::kUpper;
  else if (moving_half != "lower") {
    std::fprintf(stderr, "--moving_half %s: allowed lower, upper\n", moving_half.c_str());
    return 2;
  }
  if (force == "fixed") c.shear.force_measure = ShearForceMeasure::kFixedHalf;
  else if (force == "mean") c.shear.force_measure = ShearForceMeasure::kMeanOfHalves;
  else if (force != "moving") {
    std::fprintf(stderr, "--force %s: allowed moving, fixed, mean\n", force.c_str());
    return 2;
  }
  if (area == "corrected") c.shear.area = ShearArea::kCorrected;
  else if (area != "nominal") {
    std::fprintf(stderr, "--area %s: allowed nominal, corrected\n", area.c_str());
    return 2;
  }
  c.shear.keep_force_chains = !output.empty();
  c.concurrent_tests = concurrent;
  c.progress = [](const std::string& line) {
    std::printf("  %s\n", line.c_str());
    std::fflush(stdout);
  };
  if (progress_s > 0.0) {
    // One line per test (keyed by its stress) at most every progress_s of wall time.
    auto last = std::make_shared<std::map<double, std::chrono::steady_clock::time_point>>();
    auto mutex = std::make_shared<std::mutex>();
    const LabProgressFn stage_line = [last, mutex, progress_s](const World&, const LabProgress& p) {
      const auto now = std::chrono::steady_clock::now();
      std::lock_guard<std::mutex> lock(*mutex);
      auto it = last->find(p.target_stress_pa);
      if (it != last->end() &&
          std::chrono::duration<double>(now - it->second).count() < progress_s) {
        return;
      }
      (*last)[p.target_stress_pa] = now;
      std::printf("    %.0f kPa %s%s%s: step %lld of ~%lld, t = %.5f s, sigma_n %.2f kPa, e %.4f\n",
                  p.target_stress_pa / 1e3, p.stage, *p.phase ? " " : "", p.phase,
                  static_cast<long long>(p.step), static_cast<long long>(p.stage_steps_estimate),
                  p.time_s, p.normal_stress_pa / 1e3, p.void_ratio);
      std::fflush(stdout);
    };
    c.specimen.progress = stage_line;
    c.shear.progress = stage_line;
  }
  std::printf("direct shear campaign (%s): box %.1f mm x %.1f mm, %s, 1-2 mm by %s, "
              "v = %s, "
              "dt = %.2f t_R, friction %.2f, wall friction %.2f, consolidation friction %.2f, "
              "peak window %.2f%%, moving half %s, force on %s half, %s area, servo gain %.2f, "
              "%d threads, %d tests at once\n",
              templates.empty() ? "spheres" : "clumps", box_mm, box_mm,
              count > 0 ? (std::to_string(count) + " particles").c_str()
                        : (std::to_string(mass_g) + " g").c_str(),
              basis.c_str(),
              inertial_number > 0.0 ? ("from I = " + std::to_string(inertial_number)).c_str()
                                    : (std::to_string(velocity_mm_s) + " mm/s").c_str(),
              fraction, friction, wall_friction, consolidation_friction,
              100.0 * peak_window, moving_half.c_str(), force.c_str(), area.c_str(), servo_gain,
              omp_get_max_threads(), concurrent);
  const auto t0 = std::chrono::steady_clock::now();
  auto r = RunCampaign(c);
  if (!r.ok()) {
    std::fprintf(stderr, "error: %s\n", r.status().message().c_str());
    return 1;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);  // CPU time of every thread: the cost on a shared machine
  const double cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  std::printf("\n%d %s; time step: %s\n", r->bodies, templates.empty() ? "spheres" : "clumps",
              r->tests.front().shear.time_step_rule.c_str());
  std::printf("%10s %10s %12s %14s %12s %12s %10s %10s %10s %10s\n", "sigma_n", "e0",
              "peak tau", "peak at ratio", "resid tau", "max dilat.", "sn rms", "I (mean)", "v",
              "wall");
  std::printf("%10s %10s %12s %14s %12s %12s %10s %10s %10s %10s\n", "[kPa]", "[-]", "[kPa]",
              "[%]", "[kPa]", "[%]", "[%]", "[-]", "[mm/s]", "[s]");
  for (const CampaignTest& t : r->tests) {
    double inertial = 0.0;
    for (const ShearSample& p : t.shear.series) inertial += p.inertial_number;
    inertial /= static_cast<double>(t.shear.series.size());
    std::printf("%10.1f %10.4f %12.2f %14.1f %12.2f %12.2f %10.2f %10.1e %10.2f %10.1f\n",
                t.normal_stress_pa / 1e3, t.specimen.void_ratio,
                t.shear.peak_shear_stress_pa / 1e3, 100.0 * t.shear.peak_shear_ratio,
                t.shear.residual_shear_stress_pa / 1e3, 100.0 * t.shear.max_dilation,
                100.0 * t.shear.normal_stress_rms_deviation, inertial,
                1e3 * t.shear.rate.velocity_m_s,
                t.specimen_run.wall_seconds + t.shear.wall_seconds);
  }
  if (!templates.empty()) {
    // e0 above uses the particles' (templates') volumes, as the paper's Fig. 8; clumps that
    // fill only part of their particle pack to a smaller box volume, so it can even be < 0.
    std::printf("e0 with the clumps' own volume (templates drawn uniformly: V_clumps = share x "
                "V_particles):");
    for (const CampaignTest& t : r->tests) {
      std::printf(" %.0f kPa %.4f", t.normal_stress_pa / 1e3,
                  (1.0 + t.specimen.void_ratio) / clump_volume_share - 1.0);
    }
    std::printf("\n");
  }
  std::printf("\nMohr-Coulomb          this run                       paper (spheres | clumps)\n");
  std::printf("peak:     phi = %5.1f deg, c = %6.2f kPa, R^2 = %.4f     40 deg | 52 deg\n",
              r->peak_fit.friction_angle_deg, r->peak_fit.cohesion_pa / 1e3,
              r->peak_fit.r_squared);
  std::printf("residual: phi = %5.1f deg, c = %6.2f kPa, R^2 = %.4f     37 deg | 43 deg\n",
              r->residual_fit.friction_angle_deg, r->residual_fit.cohesion_pa / 1e3,
              r->residual_fit.r_squared);
  std::printf("wall time: %.1f s, CPU time %.1f s (all threads)\n", wall, cpu);

  // The same tests read with other conventions (no new simulation): raw peak (largest 0.2%
  // interval), force on the fixed half, per-test secant angles atan(τ/σn), the line through
  // the origin, and τ over the measured mean σn instead of the target.
  std::vector<double> sn, peak, raw, fixed_peak, res, fixed_res, sn_meas, plane_peak, plane_res;
  double sec_peak = 0.0, sec_res = 0.0;
  std::printf("\nper test: sigma_n [kPa], raw peak [kPa], smoothed peak [kPa], noise rms [kPa], "
              "fixed-half peak [kPa], fixed-half residual [kPa], secant peak/resid [deg], "
              "mean measured sigma_n [kPa], upper-box vertical stress at peak / residual [kPa]\n");
  for (const CampaignTest& t : r->tests) {
    std::vector<ShearSample> fixed = t.shear.series;
    double fr = 0.0;
    int frn = 0;
    for (ShearSample& p : fixed) {
      p.shear_stress_pa = p.shear_stress_fixed_nominal_pa;
      if (p.shear_ratio >= c.shear.residual_from_ratio - 1e-12) {
        fr += p.shear_stress_pa;
        ++frn;
      }
    }
    const PeakPick fp = PickPeak(fixed, c.shear.peak_window_ratio, c.shear.sample_interval_ratio);
    // Upper-box vertical stress: mean over the peak window and over the residual window.
    double pp = 0.0, pr = 0.0;
    int ppn = 0, prn = 0;
    for (size_t k = 1; k < t.shear.series.size(); ++k) {
      const ShearSample& p = t.shear.series[k];
      if (std::abs(p.shear_ratio - t.shear.peak_shear_ratio) <=
          0.5 * c.shear.peak_window_ratio + 1e-9) {
        pp += p.upper_box_vertical_stress_pa;
        ++ppn;
      }
      if (p.shear_ratio >= c.shear.residual_from_ratio - 1e-12) {
        pr += p.upper_box_vertical_stress_pa;
        ++prn;
      }
    }
    plane_peak.push_back(ppn > 0 ? pp / ppn : 0.0);
    plane_res.push_back(prn > 0 ? pr / prn : 0.0);
    sn.push_back(t.normal_stress_pa);
    peak.push_back(t.shear.peak_shear_stress_pa);
    raw.push_back(t.shear.peak_shear_stress_raw_pa);
    res.push_back(t.shear.residual_shear_stress_pa);
    fixed_peak.push_back(fp.peak_pa);
    fixed_res.push_back(frn > 0 ? fr / frn : 0.0);
    sn_meas.push_back(t.shear.normal_stress_mean_pa);
    sec_peak += t.shear.peak_friction_angle_deg / static_cast<double>(r->tests.size());
    sec_res += t.shear.residual_friction_angle_deg / static_cast<double>(r->tests.size());
    std::printf("%8.1f %10.2f %10.2f %8.2f %10.2f %10.2f %8.1f %6.1f %10.2f %10.2f %10.2f\n",
                t.normal_stress_pa / 1e3, t.shear.peak_shear_stress_raw_pa / 1e3,
                t.shear.peak_shear_stress_pa / 1e3, t.shear.shear_stress_noise_pa / 1e3,
                fp.peak_pa / 1e3, fixed_res.back() / 1e3, t.shear.peak_friction_angle_deg,
                t.shear.residual_friction_angle_deg, t.shear.normal_stress_mean_pa / 1e3,
                plane_peak.back() / 1e3, plane_res.back() / 1e3);
  }
  auto fit = [](const std::vector<double>& x, const std::vector<double>& y,
                MohrCoulombIntercept i) {
    auto f = FitMohrCoulomb(x, y, i);
    return f.ok() ? f.value() : MohrCoulombFit{};
  };
  const auto free_line = MohrCoulombIntercept::kFree, origin = MohrCoulombIntercept::kThroughOrigin;
  const MohrCoulombFit f_raw = fit(sn, raw, free_line), f_fix = fit(sn, fixed_peak, free_line),
                       f_fixr = fit(sn, fixed_res, free_line), f_po = fit(sn, peak, origin),
                       f_ro = fit(sn, res, origin), f_pm = fit(sn_meas, peak, free_line),
                       f_rm = fit(sn_meas, res, free_line),
                       f_pp = fit(plane_peak, peak, free_line), f_pr = fit(plane_res, res, free_line);
  std::printf("conventions [deg]: raw-peak fit %.1f (c %.2f kPa) | fixed-half fit peak %.1f "
              "resid %.1f | through origin peak %.1f resid %.1f | mean secant peak %.1f resid "
              "%.1f | vs measured sigma_n peak %.1f resid %.1f | vs upper-box vertical stress peak %.1f "
              "(c %.2f kPa) resid %.1f (c %.2f kPa)\n",
              f_raw.friction_angle_deg, f_raw.cohesion_pa / 1e3, f_fix.friction_angle_deg,
              f_fixr.friction_angle_deg, f_po.friction_angle_deg, f_ro.friction_angle_deg,
              sec_peak, sec_res, f_pm.friction_angle_deg, f_rm.friction_angle_deg,
              f_pp.friction_angle_deg, f_pp.cohesion_pa / 1e3, f_pr.friction_angle_deg,
              f_pr.cohesion_pa / 1e3);
  std::printf("SUMMARY peak %.1f deg (c %.2f kPa, R2 %.3f) residual %.1f deg (c %.2f kPa, R2 "
              "%.3f) e0 %.3f..%.3f wall %.0f s cpu %.0f s\n",
              r->peak_fit.friction_angle_deg, r->peak_fit.cohesion_pa / 1e3,
              r->peak_fit.r_squared, r->residual_fit.friction_angle_deg,
              r->residual_fit.cohesion_pa / 1e3, r->residual_fit.r_squared,
              r->tests.back().specimen.void_ratio, r->tests.front().specimen.void_ratio, wall, cpu);
  // The curves of docs/validation.md: shear stress and dilation vs shear ratio.
  std::printf("\ncurves: shear ratio [%%], then tau [kPa] and dilation [%%] per sigma_n\n");
  const size_t n = r->tests.front().shear.series.size();
  for (size_t k = 0; k < n; k += 5) {
    std::printf("%6.1f", 100.0 * r->tests.front().shear.series[k].shear_ratio);
    for (const CampaignTest& t : r->tests) {
      if (k < t.shear.series.size()) {
        std::printf("  %8.2f %7.3f", t.shear.series[k].shear_stress_pa / 1e3,
                    100.0 * t.shear.series[k].dilation);
      }
    }
    std::printf("\n");
  }
  if (!output.empty()) {
    if (Status st = WriteCampaignFile(output, r.value()); !st.ok()) {
      std::fprintf(stderr, "error: %s\n", st.message().c_str());
      return 1;
    }
    std::printf("written %s\n", output.c_str());
  }
  return 0;
}
