#include "engine/scenes/specimen.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>

#include "engine/analysis/particle_contacts.h"
#include "engine/analysis/stress.h"
#include "engine/analysis/void_ratio.h"
#include "engine/core/number_text.h"
#include "engine/physics/plane_wall.h"
#include "engine/physics/time_step.h"
#include "engine/scenes/stage.h"

namespace graindem {
namespace {

Status PositiveField(double v, const std::string& field, const char* unit) {
  if (v > 0.0 && std::isfinite(v)) return Status::Ok();
  return InvalidArgument(field + " = " + NumberText(v) + " is outside the allowed range (0, inf) " +
                         unit);
}

// Diameter drawn from the named distribution (SizeBasis).
double DrawDiameter(const SizeDistribution& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double u = unit(rng);
  if (s.basis == SizeBasis::kByNumber || s.diameter_max_m == s.diameter_min_m) {
    return s.diameter_min_m + u * (s.diameter_max_m - s.diameter_min_m);
  }
  // Mass uniform in d ⇒ number density p(d) ∝ d⁻³; inverting its CDF
  // F(d) = (d_min⁻² − d⁻²)/(d_min⁻² − d_max⁻²) gives d = (d_min⁻² − u (d_min⁻² − d_max⁻²))^(−1/2).
  const double a = 1.0 / (s.diameter_min_m * s.diameter_min_m);
  const double b = 1.0 / (s.diameter_max_m * s.diameter_max_m);
  return 1.0 / std::sqrt(a - u * (a - b));
}

Quat RandomOrientation(std::mt19937_64& rng) {
  // Uniform on SO(3) (Shoemake 1992).
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double u1 = unit(rng), u2 = unit(rng), u3 = unit(rng);
  const double two_pi = 2.0 * std::numbers::pi;
  Quat q(std::sqrt(u1) * std::cos(two_pi * u3), std::sqrt(1.0 - u1) * std::sin(two_pi * u2),
         std::sqrt(1.0 - u1) * std::cos(two_pi * u2), std::sqrt(u1) * std::sin(two_pi * u3));
  return q.normalized();
}


// Approach at constant speed, then servo on the top wall until the equilibrium criterion holds.
class ConsolidationControl final : public StepElement {
 public:
  // `approach_end` (may be empty) is called once, at the step the approach ends, before the
  // control changes anything: with the world, the control, and the mean wall stress reached.
  using ApproachEndFn =
      std::function<void(const World&, const ConsolidationControl&, double stress_pa)>;
  ConsolidationControl(const ConsolidationOptions& o, double area, ApproachEndFn approach_end)
      : options_(o),
        area_(area),
        servo_(kSpecimenTop, area, ServoWithTarget(o)),
        approach_end_(std::move(approach_end)) {}
  const char* name() const override { return "consolidation_control"; }

  Status Setup(World& world) override {
    if (resumed_) return Status::Ok();  // the walls move as they did at the checkpoint
    world.walls()[kSpecimenTop].velocity = options_.wall_speed_m_s * world.walls()[kSpecimenTop].normal;
    world.walls()[kSpecimenBottom].velocity =
        options_.wall_speed_m_s * world.walls()[kSpecimenBottom].normal;
    return Status::Ok();
  }

  Status Run(World& world, std::int64_t step) override {
    const double top = WallNormalStress(world, kSpecimenTop, area_);
    const double bottom = WallNormalStress(world, kSpecimenBottom, area_);
    if (!servo_on_) {
      if (0.5 * (top + bottom) < options_.target_stress_pa) return Status::Ok();
      if (approach_end_) approach_end_(world, *this, 0.5 * (top + bottom));
      servo_on_ = true;
      approach_time_ = world.time();
      servo_start_step_ = step;
      world.walls()[kSpecimenBottom].velocity.setZero();
    }
    servo_.Control(world, step - servo_start_step_ + 1);
    top_sum_ += top;
    bottom_sum_ += bottom;
    ++samples_;
    const std::int64_t since = step - servo_start_step_ + 1;
    if (since % options_.equilibrium.check_interval_steps != 0) return Status::Ok();
    const double top_avg = top_sum_ / static_cast<double>(samples_);
    last_top_ = top_avg;
    last_bottom_ = bottom_sum_ / static_cast<double>(samples_);
    top_sum_ = bottom_sum_ = 0.0;
    samples_ = 0;
    const EquilibriumMeasures m = MeasureEquilibrium(world, world.Contacts());
    last_ = m;
    ++checks_;
    const EquilibriumCriterion& c = options_.equilibrium;
    const bool ok = std::abs(top_avg - options_.target_stress_pa) <=
                        c.stress_tolerance * options_.target_stress_pa &&
                    m.unbalanced_force_ratio <= c.max_unbalanced_force_ratio &&
                    m.kinetic_energy_ratio <= c.max_kinetic_energy_ratio;
    passed_ = ok ? passed_ + 1 : 0;
    if (passed_ < c.consecutive_checks) return Status::Ok();
    done_ = true;
    servo_.Halt(world);
    StopStage("equilibrium reached");
    return Status::Ok();
  }

  bool done() const { return done_; }
  bool servo_on() const { return servo_on_; }
  double approach_time() const { return approach_time_; }
  double last_top() const { return last_top_; }
  double last_bottom() const { return last_bottom_; }
  const EquilibriumMeasures& last_measures() const { return last_; }
  int checks() const { return checks_; }
  int passed() const { return passed_; }
  std::int64_t servo_start_step() const { return servo_start_step_; }

  void SaveState(ConsolidationStageState* s) const {
    s->servo = servo_.state();
    s->servo_on = servo_on_;
    s->servo_start_step = servo_start_step_;
    s->approach_time_s = approach_time_;
    s->top_stress_sum_pa = top_sum_;
    s->bottom_stress_sum_pa = bottom_sum_;
    s->stress_samples = samples_;
    s->checks = checks_;
    s->checks_passed = passed_;
    s->last_top_stress_pa = last_top_;
    s->last_bottom_stress_pa = last_bottom_;
    s->last_measures = last_;
  }
  void Restore(const ConsolidationStageState& s) {
    resumed_ = true;
    servo_.Restore(s.servo);
    servo_on_ = s.servo_on;
    servo_start_step_ = s.servo_start_step;
    approach_time_ = s.approach_time_s;
    top_sum_ = s.top_stress_sum_pa;
    bottom_sum_ = s.bottom_stress_sum_pa;
    samples_ = s.stress_samples;
    checks_ = s.checks;
    passed_ = s.checks_passed;
    last_top_ = s.last_top_stress_pa;
    last_bottom_ = s.last_bottom_stress_pa;
    last_ = s.last_measures;
  }

 private:
  static ServoOptions ServoWithTarget(const ConsolidationOptions& o) {
    ServoOptions s = o.servo;
    s.target_stress_pa = o.target_stress_pa;
    return s;
  }

  ConsolidationOptions options_;
  double area_;
  WallServo servo_;
  ApproachEndFn approach_end_;
  bool servo_on_ = false, done_ = false, resumed_ = false;
  std::int64_t servo_start_step_ = 0;
  double approach_time_ = 0.0;
  double top_sum_ = 0.0, bottom_sum_ = 0.0;
  std::int64_t samples_ = 0;
  int passed_ = 0, checks_ = 0;
  double last_top_ = 0.0, last_bottom_ = 0.0;
  EquilibriumMeasures last_;
};

}  // namespace

ParticleShape SphereShapeSource::Make(double d, std::mt19937_64& /*rng*/) const {
  ParticleShape p;
  p.name = "sphere";
  const double r = 0.5 * d;
  p.members = {Sphere{Vec3::Zero(), r}};
  p.volume_m3 = std::numbers::pi / 6.0 * d * d * d;
  p.principal_moments_per_density = Vec3::Constant(0.4 * p.volume_m3 * r * r);
  p.bounding_radius_m = r;
  return p;
}

Status ValidateSpecimenOptions(const SpecimenOptions& o) {
  if (Status s = PositiveField(o.box_x_m, "specimen.box_x_m", "m"); !s.ok()) return s;
  if (Status s = PositiveField(o.box_y_m, "specimen.box_y_m", "m"); !s.ok()) return s;
  if (Status s = PositiveField(o.height_m, "specimen.height_m", "m"); !s.ok()) return s;
  if (o.count < 0) {
    return InvalidArgument("specimen.count = " + std::to_string(o.count) +
                           " is outside the allowed range [0, inf) (0 → use total_mass_kg)");
  }
  if (o.count == 0) {
    if (Status s = PositiveField(o.total_mass_kg, "specimen.total_mass_kg", "kg (count is 0)");
        !s.ok()) {
      return s;
    }
  }
  const SizeDistribution& d = o.sizes;
  if (Status s = PositiveField(d.diameter_min_m, "specimen.sizes.diameter_min_m", "m"); !s.ok()) {
    return s;
  }
  if (!(d.diameter_max_m >= d.diameter_min_m) || !std::isfinite(d.diameter_max_m)) {
    return InvalidArgument("specimen.sizes.diameter_max_m = " + NumberText(d.diameter_max_m) +
                           " is outside the allowed range [diameter_min_m = " +
                           NumberText(d.diameter_min_m) + ", inf) m");
  }
  const double smallest_side = std::min({o.box_x_m, o.box_y_m, o.height_m});
  if (d.diameter_max_m >= smallest_side) {
    return InvalidArgument("specimen.sizes.diameter_max_m = " + NumberText(d.diameter_max_m) +
                           " m must be smaller than the smallest box side (" +
                           NumberText(smallest_side) + " m)");
  }
  if (Status s = PositiveField(o.density_kg_m3, "specimen.density_kg_m3", "kg/m3"); !s.ok()) {
    return s;
  }
  if (Status s = ValidateMaterial(o.material, "specimen.material"); !s.ok()) return s;
  if (o.insertion_attempts < 1) {
    return InvalidArgument("specimen.insertion_attempts = " + std::to_string(o.insertion_attempts) +
                           " is outside the allowed range [1, inf)");
  }
  if (!o.gravity.allFinite()) return InvalidArgument("specimen.gravity_m_s2 must be finite");
  if (!(o.rayleigh_fraction > 0.0 && o.rayleigh_fraction <= kMaxRayleighFraction)) {
    return InvalidArgument("specimen.rayleigh_fraction = " + NumberText(o.rayleigh_fraction) +
                           " is outside the allowed range (0, " + NumberText(kMaxRayleighFraction) +
                           "]");
  }
  if (o.contact_fraction != 0.0 &&
      !(o.contact_fraction > 0.0 && o.contact_fraction <= kMaxContactFraction)) {
    return InvalidArgument("specimen.contact_fraction = " + NumberText(o.contact_fraction) +
                           " is outside the allowed range (0, " + NumberText(kMaxContactFraction) +
                           "]");
  }
  const ConsolidationOptions& c = o.consolidation;
  if (Status s = PositiveField(c.target_stress_pa, "consolidation.target_stress_pa", "Pa");
      !s.ok()) {
    return s;
  }
  if (Status s = PositiveField(c.wall_speed_m_s, "consolidation.wall_speed_m_s", "m/s"); !s.ok()) {
    return s;
  }
  if (!(c.friction >= 0.0) || !std::isfinite(c.friction)) {
    return InvalidArgument("consolidation.friction = " + NumberText(c.friction) +
                           " is outside the allowed range [0, inf)");
  }
  ServoOptions servo = c.servo;
  servo.target_stress_pa = c.target_stress_pa;
  if (Status s = ValidateServoOptions(servo, "consolidation.servo"); !s.ok()) return s;
  const EquilibriumCriterion& e = c.equilibrium;
  if (Status s = PositiveField(e.stress_tolerance, "consolidation.equilibrium.stress_tolerance", "");
      !s.ok()) {
    return s;
  }
  if (Status s = PositiveField(e.max_unbalanced_force_ratio,
                               "consolidation.equilibrium.max_unbalanced_force_ratio", "");
      !s.ok()) {
    return s;
  }
  if (Status s = PositiveField(e.max_kinetic_energy_ratio,
                               "consolidation.equilibrium.max_kinetic_energy_ratio", "");
      !s.ok()) {
    return s;
  }
  if (e.check_interval_steps < 1) {
    return InvalidArgument("consolidation.equilibrium.check_interval_steps = " +
                           std::to_string(e.check_interval_steps) +
                           " is outside the allowed range [1, inf)");
  }
  if (e.consecutive_checks < 1) {
    return InvalidArgument("consolidation.equilibrium.consecutive_checks = " +
                           std::to_string(e.consecutive_checks) +
                           " is outside the allowed range [1, inf)");
  }
  return PositiveField(c.max_time_s, "consolidation.max_time_s", "s");
}

namespace {

// Every third bit of the low 21 bits of v (bit k → bit 3k).
std::uint64_t SpreadBits3(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// The point's place along a Morton (Z-order) curve through cubic cells of edge `cell` from the
// origin (coordinates ≥ 0; up to 2^21 cells per axis).
std::uint64_t MortonKey(const Vec3& x, double cell) {
  std::uint64_t key = 0;
  for (int k = 0; k < 3; ++k) {
    const double c = std::clamp(x[k] / cell, 0.0, 2097151.0);
    key |= SpreadBits3(static_cast<std::uint64_t>(c)) << k;
  }
  return key;
}

}  // namespace

StatusOr<LooseSample> InsertLooseSample(const SpecimenOptions& o) {
  if (Status s = ValidateSpecimenOptions(o); !s.ok()) return s;
  const std::shared_ptr<const ShapeSource> source =
      o.shape_source ? o.shape_source : std::make_shared<SphereShapeSource>();
  std::mt19937_64 rng(o.seed);

  // 1. Sizes and shapes: `count` particles, or particles until the total mass is reached (the
  //    last one is kept if that brings the total closer to the target).
  std::vector<ParticleShape> shapes;
  double mass = 0.0;
  while (o.count > 0 ? static_cast<int>(shapes.size()) < o.count : mass < o.total_mass_kg) {
    ParticleShape p = source->Make(DrawDiameter(o.sizes, rng), rng);
    const double m = p.volume_m3 * o.density_kg_m3;
    if (o.count == 0 && mass + m - o.total_mass_kg > o.total_mass_kg - mass) break;
    mass += m;
    shapes.push_back(std::move(p));
    if (shapes.size() > 10'000'000) {
      return InvalidArgument("specimen.total_mass_kg = " + NumberText(o.total_mass_kg) +
                             " kg needs more than 10^7 particles");
    }
  }
  // 2. Largest first: random sequential addition jams on the big particles otherwise.
  std::vector<size_t> order(shapes.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return shapes[a].bounding_radius_m > shapes[b].bounding_radius_m;
  });
  const double r_max = shapes.empty() ? 0.0 : shapes[order.front()].bounding_radius_m;
  const Vec3 box(o.box_x_m, o.box_y_m, o.height_m);
  const double cell = std::max(2.0 * r_max, 1e-9);
  const auto dim = [&](double len) { return std::max(1, static_cast<int>(len / cell)); };
  const int nx = dim(box.x()), ny = dim(box.y()), nz = dim(box.z());
  std::vector<std::vector<Index>> grid(static_cast<size_t>(nx) * static_cast<size_t>(ny) *
                                       static_cast<size_t>(nz));
  auto cell_of = [&](const Vec3& p, int axis, int n) {
    return std::clamp(static_cast<int>(p[axis] / box[axis] * n), 0, n - 1);
  };
  std::vector<Vec3> centre;
  std::vector<double> radius;
  // Members of the inserted clumps in the box frame (body k's are [member_begin[k],
  // member_begin[k + 1])); a plain sphere has none here, its centre and radius say it all.
  std::vector<size_t> member_begin = {0};
  std::vector<Vec3> member_centre;
  std::vector<double> member_radius;
  std::vector<Vec3> trial_centre;  // the candidate clump's members at the attempt's pose
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  LooseSample sample;
  sample.shape_names.clear();
  // Where each particle went, in the order inserted.
  struct Placement {
    size_t shape;  // into `shapes`
    Vec3 x;
    Quat q;
    Index name;  // into sample.shape_names
  };
  std::vector<Placement> placements;
  placements.reserve(order.size());
  for (size_t idx : order) {
    const ParticleShape& p = shapes[idx];
    const double r = p.bounding_radius_m;
    // A plain sphere is tested by its radius and drawn in the order it always was (position,
    // then orientation); a clump draws its orientation with each position and is tested member
    // against member wherever the bounding spheres overlap, so that elongated grains are not kept
    // apart by the spheres around them (a 25 mm box holds the paper's 18.29 g of clumps).
    const bool sphere = p.members.size() == 1 && p.members.front().center.isZero(0.0);
    bool placed = false;
    Vec3 x;
    Quat q = Quat::Identity();
    for (int attempt = 0; attempt < o.insertion_attempts && !placed; ++attempt) {
      for (int k = 0; k < 3; ++k) x[k] = r + (box[k] - 2.0 * r) * unit(rng);
      if (!sphere) {
        q = RandomOrientation(rng);
        trial_centre.clear();
        for (const Sphere& m : p.members) trial_centre.push_back(x + q * m.center);
      }
      // Whether the candidate overlaps inserted body `other` whose bounding sphere it reaches.
      const auto overlaps = [&](size_t other) {
        if (sphere && member_begin[other] == member_begin[other + 1]) return true;
        for (size_t i = 0; i < (sphere ? 1 : p.members.size()); ++i) {
          const Vec3& a = sphere ? x : trial_centre[i];
          const double ra = p.members[i].radius;
          if (member_begin[other] == member_begin[other + 1]) {
            const double reach = ra + radius[other];
            if ((a - centre[other]).squaredNorm() < reach * reach) return true;
            continue;
          }
          for (size_t j = member_begin[other]; j < member_begin[other + 1]; ++j) {
            const double reach = ra + member_radius[j];
            if ((a - member_centre[j]).squaredNorm() < reach * reach) return true;
          }
        }
        return false;
      };
      const int cx = cell_of(x, 0, nx), cy = cell_of(x, 1, ny), cz = cell_of(x, 2, nz);
      bool free = true;
      for (int gx = std::max(0, cx - 1); gx <= std::min(nx - 1, cx + 1) && free; ++gx) {
        for (int gy = std::max(0, cy - 1); gy <= std::min(ny - 1, cy + 1) && free; ++gy) {
          for (int gz = std::max(0, cz - 1); gz <= std::min(nz - 1, cz + 1) && free; ++gz) {
            for (Index other : grid[static_cast<size_t>((gx * ny + gy) * nz + gz)]) {
              const auto k = static_cast<size_t>(other);
              const double reach = r + radius[k];
              if ((x - centre[k]).squaredNorm() < reach * reach && overlaps(k)) {
                free = false;
                break;
              }
            }
          }
        }
      }
      placed = free;
    }
    if (!placed) {
      return InvalidArgument(
          "specimen: could not insert particle " + std::to_string(centre.size() + 1) + " of " +
          std::to_string(shapes.size()) + " without overlap after insertion_attempts = " +
          std::to_string(o.insertion_attempts) +
          " tries; enlarge height_m or box, or reduce count/total_mass_kg");
    }
    const Index id = static_cast<Index>(centre.size());
    centre.push_back(x);
    radius.push_back(r);
    if (!sphere) {
      for (size_t i = 0; i < p.members.size(); ++i) {
        member_centre.push_back(trial_centre[i]);
        member_radius.push_back(p.members[i].radius);
      }
    }
    member_begin.push_back(member_centre.size());
    grid[static_cast<size_t>((cell_of(x, 0, nx) * ny + cell_of(x, 1, ny)) * nz +
                             cell_of(x, 2, nz))]
        .push_back(id);
    if (sphere) q = RandomOrientation(rng);
    auto it = std::find(sample.shape_names.begin(), sample.shape_names.end(), p.name);
    if (it == sample.shape_names.end()) {
      sample.shape_names.push_back(p.name);
      it = sample.shape_names.end() - 1;
    }
    placements.push_back({idx, x, q, static_cast<Index>(it - sample.shape_names.begin())});
  }

  // 3. The bodies in the order of options.body_order (the draws above do not depend on it).
  std::vector<size_t> body_order(placements.size());
  std::iota(body_order.begin(), body_order.end(), size_t{0});
  if (o.body_order == BodyOrder::kSpaceFillingCurve) {
    const double curve_cell = std::max({box.x(), box.y(), box.z()}) / 1024.0;
    std::vector<std::uint64_t> key(placements.size());
    for (size_t k = 0; k < placements.size(); ++k) key[k] = MortonKey(placements[k].x, curve_cell);
    std::stable_sort(body_order.begin(), body_order.end(),
                     [&key](size_t a, size_t b) { return key[a] < key[b]; });
  }
  for (size_t k : body_order) {
    const Placement& pl = placements[k];
    const ParticleShape& p = shapes[pl.shape];
    const bool sphere = p.members.size() == 1 && p.members.front().center.isZero(0.0);
    if (sphere) {
      const Index b = AddSphereBody(sample.bodies, sample.members, pl.x, Vec3::Zero(),
                                    Vec3::Zero(), p.members.front().radius, o.density_kg_m3, 0);
      sample.bodies.orientation[static_cast<size_t>(b)] = pl.q;
    } else {
      std::vector<Vec3> offsets;
      std::vector<double> radii;
      for (const Sphere& m : p.members) {
        offsets.push_back(m.center);
        radii.push_back(m.radius);
      }
      AddClumpBody(sample.bodies, sample.members, pl.x, Vec3::Zero(), Vec3::Zero(), pl.q,
                   p.volume_m3 * o.density_kg_m3, p.volume_m3,
                   p.principal_moments_per_density * o.density_kg_m3, offsets, radii, 0);
    }
    sample.body_shape.push_back(pl.name);
    sample.body_volume_m3.push_back(p.volume_m3);
  }
  return sample;
}

EquilibriumMeasures MeasureEquilibrium(const World& world,
                                       const std::vector<ContactRecord>& contacts) {
  EquilibriumMeasures m;
  const Bodies& b = world.bodies();
  double force_sum = 0.0;
  for (const Vec3& f : b.force) force_sum += f.norm();
  double fn_sum = 0.0, elastic = 0.0;
  std::int64_t n = 0;
  for (const ContactRecord& c : contacts) {
    if (!(c.normal_force > 0.0)) continue;
    fn_sum += c.normal_force;
    elastic += 0.4 * c.normal_force * c.overlap;
    ++n;
  }
  const double kinetic = world.TranslationalKineticEnergy() + world.RotationalKineticEnergy();
  if (n > 0 && b.size() > 0 && fn_sum > 0.0) {
    m.unbalanced_force_ratio =
        (force_sum / static_cast<double>(b.size())) / (fn_sum / static_cast<double>(n));
  } else {
    m.unbalanced_force_ratio = 1.0;
  }
  m.kinetic_energy_ratio = elastic > 0.0 ? kinetic / elastic : 1.0;
  return m;
}

SpecimenState MeasureSpecimenState(const World& world, double box_x, double box_y,
                                   double density, double top_stress, double bottom_stress) {
  SpecimenState s;
  const auto& walls = world.walls();
  s.height_m = walls[kSpecimenTop].point.z() - walls[kSpecimenBottom].point.z();
  s.top_stress_pa = top_stress;
  s.bottom_stress_pa = bottom_stress;
  const double side_x_area = box_y * s.height_m;
  const double side_y_area = box_x * s.height_m;
  s.side_stress_x_pa = 0.5 * (WallNormalStress(world, kSpecimenXMin, side_x_area) +
                              WallNormalStress(world, kSpecimenXMax, side_x_area));
  s.side_stress_y_pa = 0.5 * (WallNormalStress(world, kSpecimenYMin, side_y_area) +
                              WallNormalStress(world, kSpecimenYMax, side_y_area));
  const std::vector<ContactRecord> all = world.Contacts();
  const std::vector<ContactRecord> pp = ParticleContacts(all);
  const double volume = box_x * box_y * s.height_m;
  s.contact_stress_pa = ContactStressTensor(world, pp, volume);
  s.solid_volume_m3 = SolidVolume(world.bodies(), density);
  s.void_ratio = VoidRatio(volume, s.solid_volume_m3);
  s.coordination = ComputeCoordinationNumber(world.bodies().size(), pp);
  const EquilibriumMeasures m = MeasureEquilibrium(world, all);
  s.unbalanced_force_ratio = m.unbalanced_force_ratio;
  s.kinetic_energy_ratio = m.kinetic_energy_ratio;
  return s;
}

std::vector<Wall> SpecimenBoxWalls(double lx, double ly, double h) {
  return {PlaneWall("bottom", Vec3::Zero(), Vec3::UnitZ()),
          PlaneWall("top", Vec3(0, 0, h), -Vec3::UnitZ()),
          PlaneWall("x_min", Vec3::Zero(), Vec3::UnitX()),
          PlaneWall("x_max", Vec3(lx, 0, 0), -Vec3::UnitX()),
          PlaneWall("y_min", Vec3::Zero(), Vec3::UnitY()),
          PlaneWall("y_max", Vec3(0, ly, 0), -Vec3::UnitY())};
}

StatusOr<Specimen> ConsolidateSpecimen(const LooseSample& sample, const SpecimenOptions& o) {
  if (Status s = ValidateSpecimenOptions(o); !s.ok()) return s;
  if (sample.bodies.size() == 0) return InvalidArgument("specimen: the loose sample is empty");
  const auto start = std::chrono::steady_clock::now();
  const double lx = o.box_x_m, ly = o.box_y_m, h = o.height_m;
  std::vector<Wall> walls = SpecimenBoxWalls(lx, ly, h);
  // Paper §4: "the initial friction coefficient of the particles was set to zero" (default of
  // consolidation.friction).
  Material frictionless = o.material;
  frictionless.friction = o.consolidation.friction;
  frictionless.rolling_friction = 0.0;
  MaterialTable materials({frictionless});
  TimeStepRequest step_request;
  step_request.rayleigh_fraction = o.rayleigh_fraction;
  step_request.rule = o.time_step_rule;
  step_request.contact_fraction = o.contact_fraction;
  // Contact rule: grains meet at up to twice the fastest a grain can move (walls, servo, the
  // fall over the box) and are pressed by up to the target stress; walls of material 0.
  const ConsolidationOptions& cons = o.consolidation;
  step_request.load.impact_speed =
      2.0 * (cons.wall_speed_m_s + cons.servo.max_speed_m_s + std::sqrt(2.0 * o.gravity.norm() * h));
  step_request.load.stress = cons.target_stress_pa;
  step_request.load.wall_materials = {0};
  const TimeStepChoice step =
      o.time_step_rule == TimeStepRule::kRayleigh
          ? ChooseTimeStep(
                RayleighSpheresOf(sample.bodies, sample.members, materials, o.density_kg_m3),
                step_request)
          : ChooseTimeStep(
                RayleighSpheresOf(sample.bodies, sample.members, materials, o.density_kg_m3),
                ContactStepBodiesOf(sample.bodies, sample.members), materials, step_request);
  WorldSettings settings;
  settings.gravity = o.gravity;
  settings.time_step = step.time_step;
  const ConsolidationOptions& c = o.consolidation;
  settings.max_speed =
      10.0 * (c.wall_speed_m_s + c.servo.max_speed_m_s + std::sqrt(2.0 * o.gravity.norm() * h)) +
      1.0;
  World world(std::move(materials), sample.bodies, sample.members, walls, settings);

  const double area = lx * ly;
  const auto max_steps = static_cast<std::int64_t>(std::ceil(c.max_time_s / settings.time_step));
  // Where this consolidation goes on from: its own checkpoint, else another's approach (it must
  // not have reached this target yet, and be of the same step), else its start.
  std::shared_ptr<const ConsolidationStageState> from = o.checkpoints.resume;
  if (!from && o.approach_from && o.approach_from->stress_pa < c.target_stress_pa &&
      o.approach_from->time_step_s == settings.time_step &&
      o.approach_from->state.world.step < max_steps) {
    from = std::shared_ptr<const ConsolidationStageState>(o.approach_from,
                                                          &o.approach_from->state);
  }
  const std::int64_t shared_steps = from && from != o.checkpoints.resume ? from->world.step : 0;
  double wall_before = 0.0;  // of the attempts before the state this stage goes on from
  ConsolidationControl::ApproachEndFn approach_end;
  if (o.approach_end) {
    approach_end = [&o, &start, &wall_before, &settings](
                       const World& w, const ConsolidationControl& control, double stress) {
      auto snap = std::make_shared<ApproachSnapshot>();
      snap->state.world = w.ExportState();
      control.SaveState(&snap->state);
      snap->state.wall_seconds =
          wall_before +
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      snap->time_step_s = settings.time_step;
      snap->stress_pa = stress;
      o.approach_end(std::move(snap));
    };
  }
  auto control = std::make_unique<ConsolidationControl>(c, area, std::move(approach_end));
  ConsolidationControl* ctrl = control.get();
  Stage stage("consolidation", max_steps);
  if (from) {
    if (Status st = ContinueWorldFrom(world, from->world, max_steps, "consolidation", "sample");
        !st.ok()) {
      return st;
    }
    ctrl->Restore(*from);
    stage.set_first_step(world.step_count());
    wall_before = from->wall_seconds;
  }
  AddDynamicsElements(stage);
  stage.Add(std::move(control));
  if (o.checkpoints.enabled()) {
    // After the control (the state after a whole step), before the cancellation check (a drain
    // saves first, then stops). Never after the stage's last step.
    stage.Add(MakePeriodic("checkpoint", o.checkpoints.poll_steps,
                           [&o, ctrl, &start, wall_before, max_steps](World& w, std::int64_t) {
      if (ctrl->done() || w.step_count() >= max_steps || !o.checkpoints.due()) {
        return Status::Ok();
      }
      ConsolidationStageState state;
      state.world = w.ExportState();
      ctrl->SaveState(&state);
      state.wall_seconds =
          wall_before +
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return o.checkpoints.save(state);
    }));
  }
  if (o.cancel != nullptr) stage.Add(MakeCancellationCheck(o.cancel, 200));
  if (o.progress) {
    double solid = 0.0, sum_d = 0.0;
    for (double v : sample.body_volume_m3) {
      solid += v;
      sum_d += std::cbrt(6.0 / std::numbers::pi * v);
    }
    const double mean_d = sum_d / static_cast<double>(sample.body_volume_m3.size());
    const double dt = settings.time_step;
    stage.Add(MakePeriodic("progress", o.progress_interval_steps,
                           [&o, &c, ctrl, area, solid, mean_d, dt, max_steps](World& w,
                                                                              std::int64_t) {
      LabProgress p;
      p.stage = "consolidation";
      p.step = w.step_count();
      p.time_step_s = dt;
      p.time_s = w.time();
      p.target_stress_pa = c.target_stress_pa;
      p.normal_stress_pa = WallNormalStress(w, kSpecimenTop, area);
      p.height_m = w.walls()[kSpecimenTop].point.z() - w.walls()[kSpecimenBottom].point.z();
      p.expected_height_m = ExpectedConsolidatedHeight(solid, area);
      p.mean_diameter_m = mean_d;
      p.void_ratio = VoidRatio(area * p.height_m, solid);
      const EquilibriumCriterion& e = c.equilibrium;
      const std::int64_t interval = e.check_interval_steps;
      const auto servo_estimate = static_cast<std::int64_t>(kServoTimeEstimateS / dt);
      std::int64_t left = 0;
      if (!ctrl->servo_on()) {
        // Both walls close at wall_speed_m_s until the stress reaches the target, near the
        // expected height; then the servo (its measured length, below).
        p.phase = "approach";
        const double gap = std::max(p.height_m - p.expected_height_m, 0.0);
        left = static_cast<std::int64_t>(gap / (2.0 * c.wall_speed_m_s * dt)) + servo_estimate;
      } else {
        p.phase = "servo";
        const std::int64_t servo_steps = p.step - ctrl->servo_start_step();
        const std::int64_t checks_left =
            std::max<std::int64_t>(e.consecutive_checks - ctrl->passed(), 1);
        left = std::max(servo_estimate - servo_steps,
                        checks_left * interval - servo_steps % interval);
        LabEquilibrium& q = p.equilibrium;
        q.checks = ctrl->checks();
        q.checks_passed = ctrl->passed();
        q.checks_required = e.consecutive_checks;
        q.stress_pa = ctrl->checks() > 0 ? ctrl->last_top() : p.normal_stress_pa;
        q.stress_tolerance = e.stress_tolerance;
        q.unbalanced_force_ratio = ctrl->last_measures().unbalanced_force_ratio;
        q.max_unbalanced_force_ratio = e.max_unbalanced_force_ratio;
        q.kinetic_energy_ratio = ctrl->last_measures().kinetic_energy_ratio;
        q.max_kinetic_energy_ratio = e.max_kinetic_energy_ratio;
      }
      p.stage_steps_estimate = std::min(p.step + left, max_steps);
      p.fraction = p.stage_steps_estimate > 0
                       ? std::clamp(static_cast<double>(p.step) /
                                        static_cast<double>(p.stage_steps_estimate),
                                    0.0, 1.0)
                       : 0.0;
      o.progress(w, p);
      return Status::Ok();
    }));
  }
  Status s = stage.Run(world);
  if (!s.ok()) return s;
  if (!ctrl->servo_on()) {
    return FailedPrecondition(
        "consolidation: the vertical stress did not reach target_stress_pa = " +
        NumberText(c.target_stress_pa) + " Pa within max_time_s = " + NumberText(c.max_time_s) +
        " s; raise max_time_s or wall_speed_m_s, or add particles");
  }
  for (Wall& w : world.walls()) w.velocity.setZero();

  Specimen sp;
  sp.box_x_m = lx;
  sp.box_y_m = ly;
  sp.density_kg_m3 = o.density_kg_m3;
  sp.material = o.material;
  sp.gravity = o.gravity;
  sp.seed = o.seed;
  sp.target_stress_pa = c.target_stress_pa;
  sp.shape_source = o.shape_source ? o.shape_source->name() : std::string("spheres");
  sp.state = MeasureSpecimenState(world, lx, ly, o.density_kg_m3, ctrl->last_top(),
                                  ctrl->last_bottom());
  sp.state.equilibrium = ctrl->done();
  sp.bodies = world.bodies();
  sp.members = world.members();
  sp.shape_names = sample.shape_names;
  sp.body_shape = sample.body_shape;
  sp.body_volume_m3 = sample.body_volume_m3;
  sp.walls = world.walls();
  sp.run.time_step_s = settings.time_step;
  sp.run.rayleigh_time_s = step.rayleigh_time;
  sp.run.time_step_rule = step.Describe();
  sp.run.approach_time_s = ctrl->approach_time();
  sp.run.servo_time_s = world.time() - ctrl->approach_time();
  sp.run.steps = world.step_count();
  sp.run.approach_steps_shared = shared_steps;
  sp.run.wall_seconds =
      wall_before +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sp;
}

StatusOr<Specimen> MakeSpecimen(const SpecimenOptions& options) {
  StatusOr<LooseSample> sample = InsertLooseSample(options);
  if (!sample.ok()) return sample.status();
  return ConsolidateSpecimen(sample.value(), options);
}

}  // namespace graindem
