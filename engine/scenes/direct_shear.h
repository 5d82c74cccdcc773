// The direct shear test of a consolidated specimen (paper §4, Fig. 7c–d; results §5).
//
// The box: the specimen's side walls are split at mid-height into an upper and a lower box of
// finite plates; two horizontal wing plates at the shear plane keep particles from escaping
// through the gaps the relative motion opens (the moving half carries one on its trailing side,
// the fixed half one on its leading side). Friction is reset (default μ = 0.4 between particles,
// paper Table 2; 0 on the walls, docs/validation.md), one half moves along +x at constant
// velocity to the final shear displacement ratio (displacement / box width, default 20%), and
// the top wall is servo-controlled (engine/scenes/servo.h) to hold the normal stress.
//
// Conventions (named options, docs/direct-shear.md):
//   - shear force: the x-force the particles exert on the walls of the moving half (paper:
//     "force on the moving half"), of the fixed half, or the mean of the two;
//   - area: nominal Lx·Ly, or corrected (Lx − Δ)·Ly for the shrinking contact between halves;
//     both are always in the series, the option picks the one that peak/residual use;
//   - σn is the top wall force over the nominal area (the top platen spans the upper box);
//   - volume change = upper-box volume change, A (z_top − z_top,0) (paper §4: the lower box
//     keeps its volume), dilation = ΔV / V0 of the whole specimen;
//   - peak = largest value of the interval-averaged shear stress after a centred moving average
//     over peak_window_ratio of shear ratio; residual = mean over shear ratios
//     ≥ residual_from_ratio.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/analysis/fabric_tensor.h"
#include "engine/physics/time_step.h"
#include "engine/analysis/friction_mobilisation.h"
#include "engine/analysis/rose_histogram.h"
#include "engine/core/status.h"
#include "engine/scenes/lab_progress.h"
#include "engine/scenes/servo.h"
#include "engine/scenes/specimen.h"
#include "engine/scenes/stage_checkpoint.h"

namespace graindem {

enum class ShearedHalf { kLower, kUpper };
struct ShearStageState;
enum class ShearForceMeasure { kMovingHalf, kFixedHalf, kMeanOfHalves };
enum class ShearArea { kNominal, kCorrected };

struct DirectShearOptions {
  double friction = 0.4;       // particle–particle μ after the reset
  // Particle–wall μ. Paper §4 resets only "the inter-particle friction coefficient" to 0.4
  // after the frictionless consolidation, so the walls keep μ = 0; frictional side walls hold
  // the dilating upper half down and add ≈ 10° to the peak angle of a 15 mm box
  // (docs/validation.md). A lab box's walls are smooth or lubricated for the same reason.
  double wall_friction = 0.0;
  double shear_velocity_m_s = 1e-3;
  // Shear velocity from an inertial-number ceiling (accuracy presets, accuracy_presets.h):
  // > 0 → shear at the velocity that puts the specimen at I = (v/H) d / √(σn/ρ) equal to this
  // when shearing starts, in place of shear_velocity_m_s (H: height between the bottom and top
  // walls, d: number mean of the bodies' volume-equivalent diameters, σn: the target normal
  // stress, ρ: the particle density; ResolveShearRate). 0 → shear_velocity_m_s. [0, 0.01]
  double max_inertial_number = 0.0;
  // Name of the accuracy preset these options came from ("fast", "default", "accurate"), or
  // empty; recorded in the result, the engine does not read it.
  std::string accuracy;
  double max_shear_ratio = 0.2;
  ShearedHalf moving_half = ShearedHalf::kLower;
  ShearForceMeasure force_measure = ShearForceMeasure::kMovingHalf;
  ShearArea area = ShearArea::kNominal;
  double normal_stress_pa = 0.0;  // 0 → the specimen's consolidation stress
  // target_stress_pa is taken from normal_stress_pa. A higher gain than for consolidation: the
  // top wall must follow the dilation (a proportional servo lags a ramp by rate/gain); α = 0.3
  // held σn within ~2% RMS at 50 mm/s on a 400-sphere box, α = 0.05 lagged by ~6% (measured,
  // docs/direct-shear.md).
  ServoOptions servo{50e3, 0.3, 0.05, 10};
  double rayleigh_fraction = 0.1;
  TimeStepRule time_step_rule = TimeStepRule::kAuto;  // as SpecimenOptions
  double contact_fraction = 0.0;                          // 0 → kDefaultContactFraction
  double sample_interval_ratio = 0.002;  // series sample every 0.2% of shear ratio
  std::vector<double> snapshot_ratios = {0.0, 0.05, 0.10, 0.15, 0.20};
  bool peak_snapshot = true;
  double strong_fraction = 0.2;   // paper §5.2: top 20% of the normal forces (StrongContactCriterion::TopFraction)
  int rose_bins = 18;             // 10° bins over [0°, 180°)
  int mobilisation_bins = 10;     // over I_m ∈ [0, 1]
  double residual_from_ratio = 0.15;
  // Peak = largest value of the τ series after a centred moving average over this width of
  // shear ratio (0 → the largest single sample interval, biased up by the noise of a small
  // box). Default 1% = 5 samples of 0.2%: measured in docs/validation.md.
  double peak_window_ratio = 0.01;
  bool keep_force_chains = true;  // contact lists in the snapshots (for viewing)
  const std::atomic<bool>* cancel = nullptr;
  LabProgressFn progress;  // stage "shear"
  std::int64_t progress_interval_steps = 500;
  // Checkpoints within the shear stage (stage_checkpoint.h); a resumed stage must be of the
  // same specimen and options.
  StageCheckpoints<ShearStageState> checkpoints;
};

// Largest max_inertial_number accepted: 10× the quasi-static bound I ≈ 1e-3 (GDR MiDi 2004);
// above it a shear box measures a rate effect (+8 % peak at 4.4e-3, docs/performance.md).
inline constexpr double kMaxShearInertialNumber = 0.01;

// Most force-chain snapshots one shear test may record (each holds every contact).
inline constexpr size_t kMaxSnapshotRatios = 64;
Status ValidateDirectShearOptions(const DirectShearOptions& options);

// The shear rate a test of `specimen` runs at: the velocity (given, or from
// max_inertial_number), the height between the walls and the number-mean volume-equivalent
// diameter it is measured with, the target σn, and the inertial number at the start,
// I = (v/H) d / √(σn/ρ).
struct ShearRate {
  double velocity_m_s = 0.0;
  double height_m = 0.0;
  double mean_diameter_m = 0.0;
  double normal_stress_pa = 0.0;
  double inertial_number = 0.0;
  bool from_inertial_number = false;  // velocity from max_inertial_number
};
StatusOr<ShearRate> ResolveShearRate(const Specimen& specimen, const DirectShearOptions& options);

// Time steps of a shear stage: the travel max_shear_ratio · box_x at the velocity, in steps of
// time_step_s (RunDirectShear's stage length; progress estimates plan with it).
std::int64_t ShearStageSteps(double max_shear_ratio, double box_x_m, double velocity_m_s,
                             double time_step_s);

// One point of the series; forces and stresses are averages over the sample interval, the
// rest is the state at its end.
struct ShearSample {
  double time_s = 0.0;
  double shear_ratio = 0.0;          // Δ / Lx
  double displacement_m = 0.0;
  double shear_stress_pa = 0.0;      // the chosen measure and area
  double shear_stress_moving_nominal_pa = 0.0;
  double shear_stress_moving_corrected_pa = 0.0;
  double shear_stress_fixed_nominal_pa = 0.0;
  double normal_stress_pa = 0.0;     // top wall, nominal area
  double normal_stress_corrected_pa = 0.0;
  // Σ z-force the grains exert on the upper half's walls (top, upper side plates, its wing) over
  // the nominal area: the top load, plus the side-wall friction that holds a dilating upper
  // half down, plus what grains push up against the upper plates' lower edges and the wing.
  // Over normal_stress_pa it shows how much the side walls add to the load on the shear zone.
  double upper_box_vertical_stress_pa = 0.0;
  double top_wall_z_m = 0.0;
  double volume_change_m3 = 0.0;     // upper box, A (z_top − z_top,0)
  double dilation = 0.0;             // ΔV / V0
  double void_ratio = 0.0;
  double coordination_number = 0.0;
  double mean_mobilisation = 0.0;    // mean I_m over particle contacts
  double inertial_number = 0.0;      // (v/H) d_mean / √(σn/ρ), current H and σn (ShearRate)
  double kinetic_energy_j = 0.0;
};

struct MicroSnapshot {
  std::string label;  // "ratio_0.050", "peak"
  double shear_ratio = 0.0;
  double shear_stress_pa = 0.0;
  std::int64_t contacts = 0;         // particle–particle, f_n > 0
  std::int64_t strong_contacts = 0;
  double strong_threshold_n = 0.0;
  Fabric strong_fabric;
  Fabric fabric;                     // all particle contacts
  RoseHistogram strong_rose;         // mean_force = mean strong normal force per bin [N]
  FrictionMobilisation mobilisation;
  std::vector<ContactRecord> force_chains;  // particle contacts (if keep_force_chains)
  std::vector<std::uint8_t> strong;         // 1 where force_chains[k] is strong
  std::vector<Vec3> body_positions;
};

struct ShearResult {
  std::vector<ShearSample> series;
  std::vector<MicroSnapshot> snapshots;  // at snapshot_ratios, then "peak"
  double normal_stress_target_pa = 0.0;
  double peak_shear_stress_pa = 0.0;   // of the smoothed series (peak_window_ratio)
  double peak_shear_ratio = 0.0;
  double peak_shear_stress_raw_pa = 0.0;  // largest single interval average
  // RMS of the series about its moving average [Pa]: the sample noise the peak pick sees.
  double shear_stress_noise_pa = 0.0;
  double residual_shear_stress_pa = 0.0;
  double peak_friction_angle_deg = 0.0;      // atan(τ_peak / σn) of this test alone
  double residual_friction_angle_deg = 0.0;
  double max_dilation = 0.0;
  // Servo quality over the series (interval averages): mean, RMS and largest |σn − target|/target.
  double normal_stress_mean_pa = 0.0;
  double normal_stress_rms_deviation = 0.0;
  double normal_stress_max_deviation = 0.0;
  double initial_void_ratio = 0.0;
  Index bodies = 0;
  Index escaped_bodies = 0;  // centres outside both box halves at the end
  double time_step_s = 0.0;
  double rayleigh_fraction = 0.0;
  std::string time_step_rule;  // TimeStepChoice::Describe(): the step and what limits it
  ShearRate rate;  // the velocity used (options.shear_velocity_m_s is set to it) and I at start
  std::int64_t steps = 0;
  double wall_seconds = 0.0;
  DirectShearOptions options;
};

// The shear stage after one of its steps: everything RunDirectShear needs to go on from there
// with the same result as an uninterrupted run (DirectShearOptions::checkpoints).
struct ShearStageState {
  WorldState world;  // world.step: the stage's steps run
  ServoState servo;  // the top wall's
  // The recorder: where the moving half and the top wall started, the next snapshot ratio due,
  // the force sums of the sample interval under way, and the peak so far.
  double moving_x0_m = 0.0;
  double top_z0_m = 0.0;
  std::int64_t next_snapshot = 0;  // index into the sorted snapshot_ratios
  double moving_force_sum_n = 0.0, fixed_force_sum_n = 0.0, normal_force_sum_n = 0.0,
         upper_force_sum_n = 0.0;
  std::int64_t force_samples = 0;
  double best_shear_stress_pa = 0.0;  // −max double: none yet
  MicroSnapshot peak;                 // the snapshot at best_shear_stress_pa
  std::vector<ShearSample> series;
  std::vector<MicroSnapshot> snapshots;
  double wall_seconds = 0.0;  // engine wall time of the stage before this state [s]
};

// Wall indices of the shear box.
inline constexpr Index kShearBottom = 0, kShearTop = 1, kShearLowerFirst = 2, kShearUpperFirst = 6,
                       kShearMovingWing = 10, kShearFixedWing = 11, kShearWallCount = 12;

// The peak of a series (samples 1…: sample 0 is the state before shearing): the largest value
// of the centred moving average of shear_stress_pa over `window_ratio` of shear ratio (windows
// truncated at the ends; 0 → no smoothing), the largest raw sample, and the RMS of the raw
// samples about the moving average.
struct PeakPick {
  double peak_pa = 0.0;
  double peak_ratio = 0.0;
  double raw_peak_pa = 0.0;
  double noise_pa = 0.0;
};
PeakPick PickPeak(const std::vector<ShearSample>& series, double window_ratio,
                  double sample_interval_ratio);

// The summary of result->series (sample 0: the state before shearing) under the options
// conventions: peak (PickPeak), residual = mean τ over shear ratios ≥ residual_from_ratio, max
// dilation, σn mean / RMS / max deviation from result->normal_stress_target_pa (which must be
// set), and the per-test angles atan(τ / σn,target). RunDirectShear's own summary; other codes'
// series (the LIGGGHTS shear box, tests/support) are read with it too.
void SummarizeShearSeries(const DirectShearOptions& options, ShearResult* result);

StatusOr<ShearResult> RunDirectShear(const Specimen& specimen, const DirectShearOptions& options);

}  // namespace graindem
