// The paper's sphere campaign (§5.1, Fig. 8–10): one loose sample consolidated to 25, 50, 75
// and 100 kPa, each sheared to 20%; peak and residual friction angles (Mohr–Coulomb) next to
// the paper's, void ratios per σn, wall time. Results: docs/validation.md.
//
// Reduced cost (defaults; each a flag):
//   --box_mm 15          box width (paper 25 mm); specimen height/width kept ≈ the paper's 0.7
//   --count 770          spheres (paper: 18.29 g ≈ 6500 spheres); --count 0 uses --mass_g
//   --velocity_mm_s 20   shear velocity (paper 1 mm/s); the printed inertial number shows the
//                        test stays quasi-static (I < 1e-3 averaged over the height)
//   --fraction 0.2       time step / Rayleigh time (paper 0.1)
// Other flags: --mass_g, --height_mm (insertion box, default 2.4 × box), --wall_friction
// (default 0.4, paper), --threads, --seed, --output (campaign HDF5 file).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "engine/io/shear_result.h"
#include "engine/scenes/campaign.h"

using namespace graindem;

int main(int argc, char** argv) {
  double box_mm = 15.0, height_mm = 0.0, velocity_mm_s = 20.0, fraction = 0.2, mass_g = 18.29;
  double wall_friction = 0.4;
  int count = 770, threads = 0;
  unsigned long seed = 1;
  std::string output;
  for (int k = 1; k + 1 < argc; k += 2) {
    const char* f = argv[k];
    const char* v = argv[k + 1];
    if (!std::strcmp(f, "--box_mm")) box_mm = std::atof(v);
    else if (!std::strcmp(f, "--height_mm")) height_mm = std::atof(v);
    else if (!std::strcmp(f, "--count")) count = std::atoi(v);
    else if (!std::strcmp(f, "--mass_g")) mass_g = std::atof(v);
    else if (!std::strcmp(f, "--velocity_mm_s")) velocity_mm_s = std::atof(v);
    else if (!std::strcmp(f, "--fraction")) fraction = std::atof(v);
    else if (!std::strcmp(f, "--wall_friction")) wall_friction = std::atof(v);
    else if (!std::strcmp(f, "--threads")) threads = std::atoi(v);
    else if (!std::strcmp(f, "--seed")) seed = std::strtoul(v, nullptr, 10);
    else if (!std::strcmp(f, "--output")) output = v;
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
  s.rayleigh_fraction = fraction;
  s.consolidation.wall_speed_m_s = 0.1;
  s.consolidation.max_time_s = 2.0;
  c.shear.shear_velocity_m_s = velocity_mm_s * 1e-3;
  c.shear.rayleigh_fraction = fraction;
  c.shear.wall_friction = wall_friction;
  c.shear.keep_force_chains = !output.empty();
  c.progress = [](const std::string& line) {
    std::printf("  %s\n", line.c_str());
    std::fflush(stdout);
  };
  std::printf("direct shear campaign (spheres): box %.1f mm x %.1f mm, %s, v = %.1f mm/s, "
              "dt = %.2f t_R, wall friction %.2f, %d threads\n",
              box_mm, box_mm,
              count > 0 ? (std::to_string(count) + " spheres").c_str()
                        : (std::to_string(mass_g) + " g").c_str(),
              velocity_mm_s, fraction, wall_friction, omp_get_max_threads());
  const auto t0 = std::chrono::steady_clock::now();
  auto r = RunCampaign(c);
  if (!r.ok()) {
    std::fprintf(stderr, "error: %s\n", r.status().message().c_str());
    return 1;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n%d spheres\n", r->bodies);
  std::printf("%10s %10s %12s %14s %12s %12s %10s %10s %10s\n", "sigma_n", "e0", "peak tau",
              "peak at ratio", "resid tau", "max dilat.", "sn rms", "I (mean)", "wall");
  std::printf("%10s %10s %12s %14s %12s %12s %10s %10s %10s\n", "[kPa]", "[-]", "[kPa]", "[%]",
              "[kPa]", "[%]", "[%]", "[-]", "[s]");
  for (const CampaignTest& t : r->tests) {
    double inertial = 0.0;
    for (const ShearSample& p : t.shear.series) inertial += p.inertial_number;
    inertial /= static_cast<double>(t.shear.series.size());
    std::printf("%10.1f %10.4f %12.2f %14.1f %12.2f %12.2f %10.2f %10.1e %10.1f\n",
                t.normal_stress_pa / 1e3, t.specimen.void_ratio,
                t.shear.peak_shear_stress_pa / 1e3, 100.0 * t.shear.peak_shear_ratio,
                t.shear.residual_shear_stress_pa / 1e3, 100.0 * t.shear.max_dilation,
                100.0 * t.shear.normal_stress_rms_deviation, inertial,
                t.specimen_run.wall_seconds + t.shear.wall_seconds);
  }
  std::printf("\nMohr-Coulomb          this run                       paper (spheres | clumps)\n");
  std::printf("peak:     phi = %5.1f deg, c = %6.2f kPa, R^2 = %.4f     40 deg | 52 deg\n",
              r->peak_fit.friction_angle_deg, r->peak_fit.cohesion_pa / 1e3,
              r->peak_fit.r_squared);
  std::printf("residual: phi = %5.1f deg, c = %6.2f kPa, R^2 = %.4f     37 deg | 43 deg\n",
              r->residual_fit.friction_angle_deg, r->residual_fit.cohesion_pa / 1e3,
              r->residual_fit.r_squared);
  std::printf("wall time: %.1f s\n", wall);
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
