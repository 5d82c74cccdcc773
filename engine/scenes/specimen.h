// Specimen generation (paper §4, Fig. 7a–b): loose random insertion of particles without
// overlaps in a box, then frictionless consolidation — top and bottom walls approach each other
// at constant speed until the vertical stress reaches the target, then a servo holds the top
// wall at the target until the specimen is in equilibrium.
//
// Conventions the paper leaves open are named options (docs/direct-shear.md):
//   - size distribution uniform between d_min and d_max either by number or by mass,
//     size = volume-equivalent sphere diameter (for a sphere, its diameter);
//   - the servo law (engine/scenes/servo.h);
//   - the equilibrium criterion: the top-wall stress within `stress_tolerance` of the target
//     (averaged over a check interval), the unbalanced-force ratio
//       UFR = mean_b |F_b| / mean_c f_n
//     (mean resultant force on the bodies over the mean contact normal force, the PFC measure)
//     below `max_unbalanced_force_ratio`, and the kinetic energy over the elastic energy stored
//     in the contacts, E_k / Σ_c (2/5) f_n δ_n (Hertz: U = 2/5 F δ), below
//     `max_kinetic_energy_ratio`; all three on `consecutive_checks` checks in a row.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "engine/analysis/coordination_number.h"
#include "engine/core/status.h"
#include "engine/geometry/sphere.h"
#include "engine/physics/material.h"
#include "engine/physics/time_step.h"
#include "engine/scenes/lab_progress.h"
#include "engine/physics/world.h"
#include "engine/scenes/servo.h"
#include "engine/scenes/stage_checkpoint.h"

namespace graindem {

enum class SizeBasis {
  kByNumber,  // every particle's d drawn uniformly from [d_min, d_max]
  kByMass,    // the mass (volume) is spread uniformly over [d_min, d_max]: number density ∝ d⁻³
};
// The default is by mass: the paper's 18.29 g of 1–2 mm grains counted ≈ 6500, and only the mass
// basis comes near it (≈ 5040 grains against ≈ 3580 by number); LIGGGHTS' discrete distributions
// are mass fractions too (docs/direct-shear.md, "Size basis").

struct SizeDistribution {
  double diameter_min_m = 1e-3;  // volume-equivalent diameter
  double diameter_max_m = 2e-3;
  SizeBasis basis = SizeBasis::kByMass;
};

// One particle in its body frame (origin at the centre of mass, principal axes).
struct ParticleShape {
  std::string name;               // "sphere", or the template's name
  std::vector<Sphere> members;    // body frame [m]
  double volume_m3 = 0.0;         // of the real particle (for a clump: its template's volume)
  Vec3 principal_moments_per_density = Vec3::Zero();  // [m⁵]
  double bounding_radius_m = 0.0;  // from the body origin, covering every member
};

// Where particle shapes come from: plain spheres, or (with clumps) a template library whose
// templates are scaled to the drawn equivalent diameter.
class ShapeSource {
 public:
  virtual ~ShapeSource() = default;
  virtual std::string name() const = 0;
  virtual ParticleShape Make(double equivalent_diameter_m, std::mt19937_64& rng) const = 0;
};

class SphereShapeSource final : public ShapeSource {
 public:
  std::string name() const override { return "spheres"; }
  ParticleShape Make(double equivalent_diameter_m, std::mt19937_64& rng) const override;
};

struct EquilibriumCriterion {
  double stress_tolerance = 0.01;             // |σ_top − σ_target| / σ_target
  double max_unbalanced_force_ratio = 0.01;
  double max_kinetic_energy_ratio = 1e-4;
  std::int64_t check_interval_steps = 500;
  int consecutive_checks = 3;
};

struct ConsolidationStageState;
struct ApproachSnapshot;

struct ConsolidationOptions {
  double target_stress_pa = 50e3;  // σ_v, any value > 0 (paper: 25, 50, 75, 100 kPa)
  double wall_speed_m_s = 0.1;     // each of top and bottom, towards each other
  // Particle and wall μ during consolidation. Paper §4: 0 (the densest packing); a positive
  // value prepares looser specimens (docs/validation.md measures its effect on the peak).
  double friction = 0.0;
  ServoOptions servo;              // target_stress_pa is taken from above
  EquilibriumCriterion equilibrium;
  double max_time_s = 2.0;         // simulated time limit for approach + servo
};

// How the bodies of an inserted sample are numbered. Insertion draws the particles largest first
// at random places, so in the order inserted neighbours are far apart in memory and every
// contact's second body is a cache miss; along a space-filling curve through the box, bodies
// near in space are near in memory. The sample is the same either way (the same particles at the
// same places; only their numbers differ), and so is its physics up to the order of summation.
enum class BodyOrder {
  kSpaceFillingCurve,  // by the Morton (Z-order) key of the centre (the default)
  kInsertion,          // as inserted: largest first, then in the order of the draws
};

struct SpecimenOptions {
  double box_x_m = 25e-3;
  double box_y_m = 25e-3;
  double height_m = 60e-3;   // initial height of the insertion box
  int count = 0;             // particle count, or…
  double total_mass_kg = 18.29e-3;  // …total mass (paper Table 2: 18.29 g); count wins if > 0
  SizeDistribution sizes;
  double density_kg_m3 = 2600.0;
  Material material{"paper_sand", 5e7, 0.15, 0.3, 0.4, 0.0};  // Table 2
  std::shared_ptr<const ShapeSource> shape_source;  // null → plain spheres
  std::uint64_t seed = 1;
  int insertion_attempts = 2000;  // random tries per particle before giving up
  BodyOrder body_order = BodyOrder::kSpaceFillingCurve;
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  // [m/s²]
  double rayleigh_fraction = 0.1;  // Δt = fraction × smallest Rayleigh time (paper: 1/10)
  // kContact, and kAuto (the default) for clumps: Δt = contact_fraction × t_crit of the stiffest
  // contact (docs/engine.md); 0 → kDefaultContactFraction. kAuto keeps plain spheres on the
  // Rayleigh rule, bit for bit.
  TimeStepRule time_step_rule = TimeStepRule::kAuto;
  double contact_fraction = 0.0;
  ConsolidationOptions consolidation;
  const std::atomic<bool>* cancel = nullptr;
  LabProgressFn progress;  // consolidation progress (stage "consolidation")
  std::int64_t progress_interval_steps = 500;
  // Checkpoints within the consolidation (stage_checkpoint.h); a resumed consolidation must be
  // of the same loose sample and options.
  StageCheckpoints<ConsolidationStageState> checkpoints;
  // A shared approach (campaigns, engine/scenes/campaign.h). The approach — both walls closing
  // at wall_speed_m_s — is the same for every target stress until the stress reaches the
  // target, so a consolidation of the same loose sample and options to a higher target can go
  // on from where a lower one's approach ended. `approach_end` is handed this consolidation's
  // approach at its end (the state after the step the stress reached the target); given
  // `approach_from`, one of another consolidation of the same sample and options, this one goes
  // on from it when its target is above the stress reached there and its time step is the
  // same (else it starts from its start; a checkpoint in `checkpoints.resume` comes first).
  // The result is bit for bit the consolidation from the start: only the cost changes.
  std::shared_ptr<const ApproachSnapshot> approach_from;
  std::function<void(std::shared_ptr<const ApproachSnapshot>)> approach_end;
};

Status ValidateSpecimenOptions(const SpecimenOptions& options);

// Particles inserted at random, at rest, without overlaps.
struct LooseSample {
  Bodies bodies;
  MemberSpheres members;
  std::vector<std::string> shape_names;  // distinct shapes
  std::vector<Index> body_shape;         // index into shape_names per body
  std::vector<double> body_volume_m3;
};

// Wall indices of a specimen (consolidation box).
inline constexpr Index kSpecimenBottom = 0, kSpecimenTop = 1, kSpecimenXMin = 2,
                       kSpecimenXMax = 3, kSpecimenYMin = 4, kSpecimenYMax = 5;

// The consolidation box: bottom and top planes (z = 0 and h) and the four side planes of an
// lx × ly box, in the order of the kSpecimen* indices, at rest.
std::vector<Wall> SpecimenBoxWalls(double lx, double ly, double h);

struct SpecimenState {
  double height_m = 0.0;            // top − bottom wall
  double top_stress_pa = 0.0;       // interval average at the last check
  double bottom_stress_pa = 0.0;
  double side_stress_x_pa = 0.0;    // mean of the two x walls
  double side_stress_y_pa = 0.0;
  Mat3 contact_stress_pa = Mat3::Zero();  // Love–Weber, particle–particle contacts
  double solid_volume_m3 = 0.0;
  double void_ratio = 0.0;
  CoordinationNumber coordination;
  double unbalanced_force_ratio = 0.0;
  double kinetic_energy_ratio = 0.0;
  bool equilibrium = false;
};

struct SpecimenRun {
  double time_step_s = 0.0;
  double rayleigh_time_s = 0.0;
  std::string time_step_rule;     // TimeStepChoice::Describe(); empty in files written before it
  double approach_time_s = 0.0;   // constant-speed phase
  double servo_time_s = 0.0;      // until equilibrium
  std::int64_t steps = 0;
  double wall_seconds = 0.0;  // of its whole history, a shared approach's included
  // Of `steps`, those taken over from SpecimenOptions::approach_from (run once for several
  // specimens); not kept in files.
  std::int64_t approach_steps_shared = 0;
};

struct Specimen {
  double box_x_m = 0.0, box_y_m = 0.0;
  double density_kg_m3 = 0.0;
  Material material;  // as given (with its friction); consolidation ran with μ = 0
  Vec3 gravity = Vec3::Zero();
  std::uint64_t seed = 0;
  double target_stress_pa = 0.0;
  std::string shape_source;
  Bodies bodies;
  MemberSpheres members;
  std::vector<std::string> shape_names;
  std::vector<Index> body_shape;
  std::vector<double> body_volume_m3;
  std::vector<Wall> walls;  // bottom, top, x_min, x_max, y_min, y_max (at rest)
  SpecimenState state;
  SpecimenRun run;
};

struct EquilibriumMeasures {
  double unbalanced_force_ratio = 0.0;
  double kinetic_energy_ratio = 0.0;
};

// The consolidation after one of its steps: everything ConsolidateSpecimen needs to go on from
// there with the same specimen as an uninterrupted run (SpecimenOptions::checkpoints).
struct ConsolidationStageState {
  WorldState world;  // world.step: the stage's steps run
  ServoState servo;  // the top wall's (servo phase)
  bool servo_on = false;               // the approach has ended
  std::int64_t servo_start_step = 0;   // the stage step the servo phase began at
  double approach_time_s = 0.0;
  // The top and bottom stresses summed over the check interval under way, and the last check.
  double top_stress_sum_pa = 0.0, bottom_stress_sum_pa = 0.0;
  std::int64_t stress_samples = 0;
  int checks = 0, checks_passed = 0;
  double last_top_stress_pa = 0.0, last_bottom_stress_pa = 0.0;
  EquilibriumMeasures last_measures;
  double wall_seconds = 0.0;  // engine wall time of the stage before this state [s]
};

// The end of a consolidation's approach (SpecimenOptions::approach_end).
struct ApproachSnapshot {
  ConsolidationStageState state;  // servo_on false: the approach goes on from here
  double time_step_s = 0.0;       // of the consolidation it was taken from
  double stress_pa = 0.0;         // mean top and bottom wall stress after the state's step
};

// Draws the particle sizes and inserts them (largest first) at random without overlaps.
StatusOr<LooseSample> InsertLooseSample(const SpecimenOptions& options);

// Frictionless consolidation of `sample` to options.consolidation.target_stress_pa.
StatusOr<Specimen> ConsolidateSpecimen(const LooseSample& sample, const SpecimenOptions& options);

// Both.
StatusOr<Specimen> MakeSpecimen(const SpecimenOptions& options);

// Measures the state of a world holding a specimen box (walls as in kSpecimen*), with the
// given top/bottom stresses (e.g. interval averages).
SpecimenState MeasureSpecimenState(const World& world, double box_x, double box_y,
                                   double density, double top_stress, double bottom_stress);

// Equilibrium measures of the last force computation.
// For the progress estimate of a consolidation (the steps it has left), not for the physics:
// the void ratio the approach is expected to end near (frictionless 1–2 mm spheres in 8–25 mm
// boxes: e = 0.56–0.64 at 50 kPa, docs/direct-shear.md), and the servo phase's simulated time
// (measured 0.01–0.03 s).
inline constexpr double kExpectedConsolidatedVoidRatio = 0.6;
inline constexpr double kServoTimeEstimateS = 0.02;
inline double ExpectedConsolidatedHeight(double solid_volume_m3, double box_area_m2) {
  return solid_volume_m3 * (1.0 + kExpectedConsolidatedVoidRatio) / box_area_m2;
}

EquilibriumMeasures MeasureEquilibrium(const World& world,
                                       const std::vector<ContactRecord>& contacts);

}  // namespace graindem
