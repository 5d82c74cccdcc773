// The direct shear box of engine/scenes/direct_shear.h in LIGGGHTS 3.8, for side-by-side
// campaigns (bench/liggghts_shear_campaign.cc, docs/validation-liggghts.md): the same grains,
// box, wings, wall friction, servo target and shear rate, read with graindem's conventions
// (SummarizeShearSeries).
//
// The box is built of mesh walls (ASCII STL, `fix mesh/surface/stress`, Hertz with tangential
// history as graindem's walls):
//   bottom  z = z_bottom, over [−2 r_max, Lx + 2 r_max] × [−2 r_max, Ly + 2 r_max] (graindem: an
//           infinite plane), moving with the lower half;
//   lower   the lower box's four side plates z ∈ [z_bottom − 2 r_max, z_mid] and its wing (the
//           moving half's, trailing side x ∈ [−w, 0] at z_mid), moving along +x at v;
//   upper   the upper box's side plates z ∈ [z_mid, z_top + (z_top − z_mid) + 2 r_max] and its
//           wing (the fixed half's, leading side x ∈ [Lx, Lx + w]), at rest;
//   top     z = z_top over the upper box (plus 2 r_max), `fix mesh/surface/stress/servo` along z.
// w = max_shear_ratio · Lx + 4 r_max, as graindem. Only the lower half moves (the LIGGGHTS servo
// cannot be combined with a second motion of the same mesh, so a moving upper half would need a
// servo of another kind); moving_half = kUpper is refused.
//
// The servo: LIGGGHTS' proportional law v = −v_max · kp · (F_target − F) / F_target along the
// axis, clamped to v_max, against graindem's v = α (F_target − F) / (k_w Δt) clamped to v_max.
// They are the same law when kp = α F_target / (k_w Δt v_max); k_w (Σ 2 Y* √(R δ) over the spheres
// touching the top, graindem's WallServo::ContactStiffness) is evaluated once, from the state the
// stage starts from, where graindem re-evaluates it every 10 steps.
#pragma once

#include <string>

#include "engine/core/status.h"
#include "engine/scenes/direct_shear.h"
#include "engine/scenes/specimen.h"

namespace graindem::liggghts {

struct ShearBoxOptions {
  std::string work_dir;  // created if missing
  // As for graindem: friction, wall_friction, shear_velocity_m_s (used as given: resolve an
  // inertial number first, ResolveShearRate), max_shear_ratio, normal_stress_pa (0 → the
  // specimen's), servo (gain α, v_max), sample_interval_ratio, peak_window_ratio,
  // residual_from_ratio, force_measure, area.
  DirectShearOptions shear;
  double time_step = 0.0;      // [s]
  double neighbor_skin = 0.0;  // [m]; 0 → 0.5 × the smallest radius (graindem's default)
  int mpi_ranks = 1;
};

struct ShearBoxRun {
  ShearResult result;               // series and summary in graindem's conventions
  double wall_stiffness_n_m = 0.0;  // k_w at the start [N/m]
  double servo_kp = 0.0;            // LIGGGHTS kp from α, k_w, Δt, v_max
  double loop_seconds = 0.0;        // LIGGGHTS' "Loop time of …"
  long long lost_atoms = 0;         // atoms LIGGGHTS dropped (left its domain)
};

// Shears a specimen of spheres (one member per body) in LIGGGHTS, starting from its positions,
// velocities and angular velocities, between the specimen's bottom and top walls.
StatusOr<ShearBoxRun> RunDirectShear(const Specimen& specimen, const ShearBoxOptions& options);

// Consolidation of a loose sample in LIGGGHTS, as ConsolidateSpecimen: friction 0 (particles
// and walls), the side walls planes (`primitive`), the bottom and top mesh planes approaching
// at wall_speed_m_s each until the mean of their stresses reaches the target (checked every
// step), then the bottom stops and the top follows graindem's servo law
// v = clamp(α (F_target − F) / (k_w Δt), ±v_max) (consolidation.servo; k_w from the state where
// the approach ended, held fixed), written in the platens' `move/mesh linear/variable`
// velocities so that both phases are one uninterrupted LIGGGHTS run (a run that starts again
// gives every existing contact an uncapped tangential damping force, which spins frictionless
// grains). It ends when the top stress averaged over each check interval is within
// stress_tolerance of the target and the kinetic energy (translational + rotational) is at most
// max_kinetic_energy_ratio × U_est, on consecutive_checks checks in a row, or when max_time_s
// runs out (then equilibrium = false). U_est = (2/5) σ V δ*/d̄ stands in for graindem's
// Σ_c (2/5) f_n δ_n (LIGGGHTS' input language cannot sum it): δ* is the Hertz overlap of two
// spheres of the mean diameter d̄ pressed by σ d̄², V the box volume. graindem's
// unbalanced-force criterion has no counterpart here. The approach is run first alone (to find
// its last step S and the state there), then again to S, then with the servo phase (serial
// LIGGGHTS is deterministic, so all three agree up to S).
struct ConsolidationRunOptions {
  std::string work_dir;
  SpecimenOptions specimen;    // box, density, material, gravity, consolidation
  double time_step = 0.0;      // [s]
  double neighbor_skin = 0.0;  // [m]; 0 → 0.5 × the smallest radius
  int mpi_ranks = 1;
};

struct ConsolidationRun {
  Specimen specimen;  // bodies at the end, walls at rest, state (void ratio, height, stresses)
  double approach_time_s = 0.0, servo_time_s = 0.0;
  double kinetic_energy_j = 0.0;           // at the end
  double elastic_energy_estimate_j = 0.0;  // U_est
  double servo_kp = 0.0;  // α F_target / (k_w Δt v_max): the gain as a LIGGGHTS servo kp
  double loop_seconds = 0.0;
  double wall_seconds = 0.0;
};

StatusOr<ConsolidationRun> ConsolidateSample(const LooseSample& sample,
                                             const ConsolidationRunOptions& options);

}  // namespace graindem::liggghts
