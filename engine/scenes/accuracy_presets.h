// Accuracy presets: the knobs that trade run time against error, chosen from the measurements of
// bench/accuracy_time_step.cc, bench/accuracy_mass_properties.cc and bench/accuracy_shear.cc
// (docs/performance.md, "Run time against error"). Each preset states the error it buys, measured against a converged
// reference in the same benchmark run (2026-12-14, one thread):
//
//   preset    t/t_R  restitution error   energy error, e = 1  mass properties (QMC)
//                    RMS (max)           512 / 64 spheres
//   fast      0.2    3.8 % (11 %)        4e-4 / 1.2e-3        2^16 points: volume 1e-3, moments 3e-3
//   default   0.1    1.8 % (4.9 %)       1.1e-4 / 3.5e-4      2^17: 7e-4, 1.8e-3
//   accurate  0.05   0.8 % (2.0 %)       4e-5 / < 1e-4        2^20: 2.4e-4, 5e-4
//
// Restitution: head-on impacts of 1 mm paper-material spheres at 0.1 / 1 / 10 m/s with e = 0.3
// and 0.9, over 8 phases of first touch within a step, relative to 0.005 t_R (the e = 0.3 cases
// carry almost all of it: 2.5 % RMS at 0.1 t_R against 0.15 % for e = 0.9). Energy: the largest
// |E(t) − E0| / E0 of a closed box of 512 (64) elastic spheres over the same simulated time. Mass
// properties: relative RMS errors of the volume and principal moments of an ellipsoid against
// exact. The cost of stepping is ∝ 1/fraction (fast 0.5×, accurate 2× the default) where
// neighbour rebuilds are rare (beds, shear tests).
// Direct shear (bench/accuracy_shear.cc, 400 spheres, 3 specimens, against 0.05 t_R and
// I = 2.8e-4): peak / residual τ/σn change by −0.000 / +0.003 at 0.1 t_R, −0.006 / +0.017 at
// 0.2 t_R (fast), but −0.39 / −0.20 at 0.3 t_R: frictional shear needs ≤ 0.2 t_R. Shear velocity
// as an inertial-number ceiling I = (v/H) d / √(σn/ρ): at I = 1.1e-3 the peak moved −0.001 and
// the residual −0.009 (± 0.009); at I = 4.4e-3 the peak rose by +0.08 (8 %). The accurate
// ceiling (1e-4) was not measured separately: it is a margin below the converged reference.
// The default preset reproduces the engine's defaults (kDefaultRayleighFraction; the shape
// template's clump sampling, 2^13 points × 16 replicas; DirectShearOptions' 1 mm/s is below its
// ceiling for the paper's boxes). In a job spec (ShearOptions.accuracy) the ceiling becomes the
// shear velocity, the fastest the preset allows (DirectShearOptions::max_inertial_number,
// resolved from the specimen when the test starts; docs/direct-shear.md).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace graindem {

struct AccuracyPreset {
  std::string_view name;
  double rayleigh_fraction = 0.1;     // time step / smallest Rayleigh time
  double max_inertial_number = 3e-4;  // shear velocity ceiling, I = (v/H) d / √(σn/ρ)
  std::int64_t mass_sample_points_per_replica = 1 << 13;  // quasi-Monte Carlo, per replica
  int mass_sample_replicas = 16;
  double restitution_error = 0.02;  // stated bound on the RMS restitution error, relative
  double energy_error = 5e-4;       // stated bound, relative (e = 1 gas of 64–512 spheres)
  double volume_error = 1e-3;       // stated bound on the RMS sampled-volume error, relative
};

inline constexpr AccuracyPreset kFastAccuracy{"fast", 0.2, 1e-3, 1 << 12, 16, 0.04, 2e-3, 1.5e-3};
inline constexpr AccuracyPreset kDefaultAccuracy{"default", 0.1, 3e-4, 1 << 13, 16,
                                                 0.02, 5e-4, 1e-3};
inline constexpr AccuracyPreset kAccurateAccuracy{"accurate", 0.05, 1e-4, 1 << 16, 16,
                                                  0.01, 2e-4, 4e-4};

// The three tiers, cheapest first.
inline constexpr std::array<AccuracyPreset, 3> kAccuracyPresets{kFastAccuracy, kDefaultAccuracy,
                                                                kAccurateAccuracy};

// The campaign preset, measured on the paper's whole campaign (18.29 g of spheres by mass in the
// 25 × 25 mm box, 25–100 kPa; docs/validation.md, "The paper's box"): the default tier's step
// (0.1 t_R, so the specimens are the default's, bit for bit) and the fast tier's shear-rate
// ceiling I ≤ 1e-3 (40–76 mm/s there instead of 20 mm/s); what it costs and changes against
// 0.1 t_R at 20 mm/s is measured there. The fast tier's 0.2 t_R is not used: in that campaign
// it moved φ_peak by −2 to −4° (other specimens, and lower peaks at 100 kPa).
inline constexpr AccuracyPreset kCampaignAccuracy{"campaign", 0.1, 1e-3, 1 << 13, 16,
                                                  0.02, 5e-4, 1e-3};

// Every preset a job or a command can name (copies, for tests that visit each one).
inline constexpr std::array<AccuracyPreset, 4> kNamedPresets{
    kFastAccuracy, kDefaultAccuracy, kAccurateAccuracy, kCampaignAccuracy};

// The preset of that name ("fast", "default", "accurate", "campaign"), or nullptr.
inline const AccuracyPreset* FindAccuracyPreset(std::string_view name) {
  for (const AccuracyPreset& p : kAccuracyPresets) {
    if (p.name == name) return &p;
  }
  return name == kCampaignAccuracy.name ? &kCampaignAccuracy : nullptr;
}

// Shear velocity [m/s] that puts a box of height H [m], mean diameter d [m], normal stress σn
// [Pa] and particle density ρ [kg/m³] at inertial number I.
inline double ShearVelocityForInertialNumber(double inertial_number, double height_m,
                                             double diameter_m, double normal_stress_pa,
                                             double density_kg_m3) {
  return inertial_number * height_m / diameter_m * std::sqrt(normal_stress_pa / density_kg_m3);
}

}  // namespace graindem
