#include "engine/scenes/direct_shear.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "engine/analysis/coordination_number.h"
#include "engine/analysis/inertial_number.h"
#include "engine/analysis/particle_contacts.h"
#include "engine/analysis/stress.h"
#include "engine/analysis/strong_contacts.h"
#include "engine/analysis/void_ratio.h"
#include "engine/core/number_text.h"
#include "engine/physics/time_step.h"
#include "engine/scenes/accuracy_presets.h"
#include "engine/scenes/stage.h"

namespace graindem {
namespace {

Wall Plate(const std::string& name, const Vec3& centre, const Vec3& normal, const Vec3& axis_u,
           double half_u, double half_v, Index material) {
  Wall w;
  w.name = name;
  w.kind = WallKind::kPlate;
  w.point = centre;
  w.normal = normal;
  w.axis_u = axis_u;
  w.half_u = half_u;
  w.half_v = half_v;
  w.material = material;
  return w;
}

// Geometry of the split box at the start of shearing.
struct BoxGeometry {
  double lx = 0.0, ly = 0.0;
  double z_bottom = 0.0, z_top = 0.0, z_mid = 0.0;
  double margin = 0.0;      // one largest member diameter
  double wing_length = 0.0;
};

// Four side plates of one half spanning z ∈ [z0, z1] with x_min at `x0`.
void AddHalf(std::vector<Wall>& walls, const std::string& prefix, const BoxGeometry& g, double x0,
             double z0, double z1, Index material) {
  const double zc = 0.5 * (z0 + z1), hz = 0.5 * (z1 - z0);
  walls.push_back(Plate(prefix + "_x_min", Vec3(x0, 0.5 * g.ly, zc), Vec3::UnitX(), Vec3::UnitY(),
                        0.5 * g.ly, hz, material));
  walls.push_back(Plate(prefix + "_x_max", Vec3(x0 + g.lx, 0.5 * g.ly, zc), -Vec3::UnitX(),
                        Vec3::UnitY(), 0.5 * g.ly, hz, material));
  walls.push_back(Plate(prefix + "_y_min", Vec3(x0 + 0.5 * g.lx, 0.0, zc), Vec3::UnitY(),
                        Vec3::UnitZ(), hz, 0.5 * g.lx, material));
  walls.push_back(Plate(prefix + "_y_max", Vec3(x0 + 0.5 * g.lx, g.ly, zc), -Vec3::UnitY(),
                        Vec3::UnitZ(), hz, 0.5 * g.lx, material));
}

std::vector<Wall> BuildShearBox(const BoxGeometry& g, Index material) {
  std::vector<Wall> walls;
  Wall bottom;
  bottom.name = "bottom";
  bottom.point = Vec3(0, 0, g.z_bottom);
  bottom.normal = Vec3::UnitZ();
  bottom.material = material;
  Wall top = bottom;
  top.name = "top";
  top.point = Vec3(0, 0, g.z_top);
  top.normal = -Vec3::UnitZ();
  walls.push_back(bottom);
  walls.push_back(top);
  // The upper box reaches well above the top wall so that dilation never lifts the top wall
  // past its side walls.
  const double upper_top = g.z_top + (g.z_top - g.z_mid) + g.margin;
  AddHalf(walls, "lower", g, 0.0, g.z_bottom - g.margin, g.z_mid, material);
  AddHalf(walls, "upper", g, 0.0, g.z_mid, upper_top, material);
  // Wings at the shear plane: the moving half's on its trailing (x_min) side reaching back, the
  // fixed half's on its leading (x_max) side reaching forward; together they close the strips
  // of width Δ where one half overhangs the other.
  const double hw = 0.5 * g.wing_length;
  walls.push_back(Plate("wing_moving", Vec3(-hw, 0.5 * g.ly, g.z_mid), Vec3::UnitZ(),
                        Vec3::UnitX(), hw, 0.5 * g.ly, material));
  walls.push_back(Plate("wing_fixed", Vec3(g.lx + hw, 0.5 * g.ly, g.z_mid), Vec3::UnitZ(),
                        Vec3::UnitX(), hw, 0.5 * g.ly, material));
  return walls;
}

// Which walls move with the sheared half.
std::vector<Index> HalfWalls(ShearedHalf half, bool moving) {
  const bool lower = (half == ShearedHalf::kLower) == moving;
  std::vector<Index> w = {lower ? kShearBottom : kShearTop};
  const Index first = lower ? kShearLowerFirst : kShearUpperFirst;
  for (Index k = 0; k < 4; ++k) w.push_back(first + k);
  w.push_back(moving ? kShearMovingWing : kShearFixedWing);
  return w;
}

class ShearRecorder final : public StepElement {
 public:
  ShearRecorder(const DirectShearOptions& o, const BoxGeometry& g, double density,
                double mean_diameter, double solid_volume, WallServo* servo, ShearResult* out)
      : o_(o), g_(g), density_(density), mean_diameter_(mean_diameter),
        solid_volume_(solid_volume), servo_(servo), out_(out),
        moving_(HalfWalls(o.moving_half, true)), fixed_(HalfWalls(o.moving_half, false)) {
    // The upper half's walls: top, upper side plates, and the wing at the upper half's side.
    upper_ = {kShearTop, kShearUpperFirst, kShearUpperFirst + 1, kShearUpperFirst + 2,
              kShearUpperFirst + 3,
              o.moving_half == ShearedHalf::kUpper ? kShearMovingWing : kShearFixedWing};
  }
  const char* name() const override { return "shear_recorder"; }

  Status Setup(World& world) override {
    const double v = o_.shear_velocity_m_s;
    sample_every_ = std::max<std::int64_t>(
        1, std::llround(o_.sample_interval_ratio * g_.lx / (v * world.time_step())));
    snapshot_ratios_ = o_.snapshot_ratios;
    std::sort(snapshot_ratios_.begin(), snapshot_ratios_.end());
    // Resumed: the state after a step, taken from a checkpoint (Restore), walls moving.
    if (resumed_) return Status::Ok();
    for (Index w : moving_) world.walls()[static_cast<size_t>(w)].velocity.x() = v;
    x0_ = world.walls()[static_cast<size_t>(moving_[1])].point.x();
    top0_ = world.walls()[kShearTop].point.z();
    next_snapshot_ = 0;
    // State before shearing: forces of the (frictional) set-up computation.
    world.UpdateNeighbors();
    world.ComputeForces();
    Accumulate(world);
    TakeDueSnapshots(world, 0.0, CurrentShearStress());
    Sample(world);
    return Status::Ok();
  }

  Status Run(World& world, std::int64_t step) override {
    Accumulate(world);
    const double ratio = Displacement(world) / g_.lx;
    const bool last = ratio >= o_.max_shear_ratio - 1e-12;
    finished_ = last;
    if (step % sample_every_ == 0 || last) {
      Sample(world);
      const double tau = CurrentShearStress();
      if (o_.peak_snapshot && tau > best_tau_) {
        best_tau_ = tau;
        peak_ = TakeSnapshot(world, "peak", ratio, tau);
      }
    }
    TakeDueSnapshots(world, ratio, out_->series.empty() ? 0.0 : out_->series.back().shear_stress_pa);
    if (last) StopStage("final shear ratio reached");
    return Status::Ok();
  }

  bool has_peak() const { return o_.peak_snapshot && best_tau_ > -std::numeric_limits<double>::max(); }
  MicroSnapshot take_peak() { return std::move(peak_); }
  // The step just run was the stage's last (the final shear ratio is reached).
  bool finished() const { return finished_; }

  void SaveState(ShearStageState* s) const {
    s->moving_x0_m = x0_;
    s->top_z0_m = top0_;
    s->next_snapshot = static_cast<std::int64_t>(next_snapshot_);
    s->moving_force_sum_n = moving_sum_;
    s->fixed_force_sum_n = fixed_sum_;
    s->normal_force_sum_n = normal_sum_;
    s->upper_force_sum_n = plane_sum_;
    s->force_samples = n_;
    s->best_shear_stress_pa = best_tau_;
    s->peak = peak_;
    s->series = out_->series;
    s->snapshots = out_->snapshots;
  }
  void Restore(const ShearStageState& s) {
    resumed_ = true;
    x0_ = s.moving_x0_m;
    top0_ = s.top_z0_m;
    next_snapshot_ = static_cast<size_t>(std::max<std::int64_t>(s.next_snapshot, 0));
    moving_sum_ = s.moving_force_sum_n;
    fixed_sum_ = s.fixed_force_sum_n;
    normal_sum_ = s.normal_force_sum_n;
    plane_sum_ = s.upper_force_sum_n;
    n_ = s.force_samples;
    best_tau_ = s.best_shear_stress_pa;
    peak_ = s.peak;
    out_->series = s.series;
    out_->snapshots = s.snapshots;
  }

 private:
  double Displacement(const World& world) const {
    return world.walls()[static_cast<size_t>(moving_[1])].point.x() - x0_;
  }

  double SumX(const World& world, const std::vector<Index>& walls) const {
    double f = 0.0;
    for (Index w : walls) f += world.wall_forces()[static_cast<size_t>(w)].x();
    return f;
  }

  void Accumulate(const World& world) {
    // Particles resist the +x motion of the moving half (force on it along −x) and drag the
    // fixed half along +x.
    moving_sum_ += -SumX(world, moving_);
    fixed_sum_ += SumX(world, fixed_);
    normal_sum_ += servo_->MeasuredStress(world) * servo_->area();
    double plane = 0.0;
    for (Index w : upper_) plane += world.wall_forces()[static_cast<size_t>(w)].z();
    plane_sum_ += plane;
    ++n_;
  }

  double CurrentShearStress() const {
    return out_->series.empty() ? 0.0 : out_->series.back().shear_stress_pa;
  }

  void Sample(World& world) {
    const double n = static_cast<double>(std::max<std::int64_t>(1, n_));
    const double f_moving = moving_sum_ / n, f_fixed = fixed_sum_ / n, f_normal = normal_sum_ / n;
    const double f_plane = plane_sum_ / n;
    moving_sum_ = fixed_sum_ = normal_sum_ = plane_sum_ = 0.0;
    n_ = 0;
    ShearSample s;
    s.time_s = world.time();
    s.displacement_m = Displacement(world);
    s.shear_ratio = s.displacement_m / g_.lx;
    const double a_nom = g_.lx * g_.ly;
    const double a_cor = std::max(1e-30, (g_.lx - std::abs(s.displacement_m)) * g_.ly);
    s.shear_stress_moving_nominal_pa = f_moving / a_nom;
    s.shear_stress_moving_corrected_pa = f_moving / a_cor;
    s.shear_stress_fixed_nominal_pa = f_fixed / a_nom;
    double f = f_moving;
    if (o_.force_measure == ShearForceMeasure::kFixedHalf) f = f_fixed;
    if (o_.force_measure == ShearForceMeasure::kMeanOfHalves) f = 0.5 * (f_moving + f_fixed);
    s.shear_stress_pa = f / (o_.area == ShearArea::kNominal ? a_nom : a_cor);
    s.normal_stress_pa = f_normal / a_nom;
    s.normal_stress_corrected_pa = f_normal / a_cor;
    s.upper_box_vertical_stress_pa = f_plane / a_nom;
    s.top_wall_z_m = world.walls()[kShearTop].point.z();
    s.volume_change_m3 = a_nom * (s.top_wall_z_m - top0_);
    const double height = s.top_wall_z_m - g_.z_bottom;
    s.dilation = (height - (top0_ - g_.z_bottom)) / (top0_ - g_.z_bottom);
    s.void_ratio = VoidRatio(a_nom * height, solid_volume_);
    const std::vector<ContactRecord> pp = ParticleContacts(world.Contacts());
    s.coordination_number = ComputeCoordinationNumber(world.bodies().size(), pp).z;
    s.mean_mobilisation =
        ComputeFrictionMobilisation(pp, ContactFriction(world, pp), 1).mean;
    s.inertial_number = InertialNumber(o_.shear_velocity_m_s / height, mean_diameter_,
                                       s.normal_stress_pa, density_);
    s.kinetic_energy_j = world.TranslationalKineticEnergy() + world.RotationalKineticEnergy();
    out_->series.push_back(s);
  }

  void TakeDueSnapshots(World& world, double ratio, double tau) {
    while (next_snapshot_ < snapshot_ratios_.size() &&
           ratio >= snapshot_ratios_[next_snapshot_] - 1e-12) {
      char label[32];
      std::snprintf(label, sizeof label, "ratio_%.3f", snapshot_ratios_[next_snapshot_]);
      out_->snapshots.push_back(TakeSnapshot(world, label, ratio, tau));
      ++next_snapshot_;
    }
  }

  MicroSnapshot TakeSnapshot(const World& world, const std::string& label, double ratio,
                             double tau) const {
    MicroSnapshot m;
    m.label = label;
    m.shear_ratio = ratio;
    m.shear_stress_pa = tau;
    std::vector<ContactRecord> pp = ParticleContacts(world.Contacts());
    m.contacts = static_cast<std::int64_t>(pp.size());
    const StrongContacts strong =
        SelectStrongContacts(pp, StrongContactCriterion::TopFraction(o_.strong_fraction));
    m.strong_contacts = static_cast<std::int64_t>(strong.indices.size());
    m.strong_threshold_n = strong.threshold_force;
    std::vector<Vec3> all_n, strong_n;
    std::vector<double> strong_f;
    for (const ContactRecord& c : pp) all_n.push_back(c.normal);
    m.strong.assign(pp.size(), 0);
    for (size_t k : strong.indices) {
      strong_n.push_back(pp[k].normal);
      strong_f.push_back(pp[k].normal_force);
      m.strong[k] = 1;
    }
    m.fabric = ComputeFabric(all_n);
    m.strong_fabric = ComputeFabric(strong_n);
    m.strong_rose = ComputeRoseHistogram(strong_n, strong_f, o_.rose_bins);
    m.mobilisation = ComputeFrictionMobilisation(pp, ContactFriction(world, pp), o_.mobilisation_bins);
    if (o_.keep_force_chains) {
      m.force_chains = std::move(pp);
      m.body_positions = world.bodies().position;
    } else {
      m.strong.clear();
    }
    return m;
  }

  DirectShearOptions o_;
  BoxGeometry g_;
  double density_, mean_diameter_, solid_volume_;
  WallServo* servo_;
  ShearResult* out_;
  std::vector<Index> moving_, fixed_;
  std::vector<double> snapshot_ratios_;
  size_t next_snapshot_ = 0;
  std::int64_t sample_every_ = 1;
  double x0_ = 0.0, top0_ = 0.0;
  std::vector<Index> upper_;
  double moving_sum_ = 0.0, fixed_sum_ = 0.0, normal_sum_ = 0.0, plane_sum_ = 0.0;
  std::int64_t n_ = 0;
  double best_tau_ = -std::numeric_limits<double>::max();
  MicroSnapshot peak_;
  bool resumed_ = false, finished_ = false;
};

Index CountEscaped(const World& world, const BoxGeometry& g, ShearedHalf half, double displacement) {
  const double lower_x0 = half == ShearedHalf::kLower ? displacement : 0.0;
  const double upper_x0 = half == ShearedHalf::kUpper ? displacement : 0.0;
  const double z_top = world.walls()[kShearTop].point.z();
  Index escaped = 0;
  const auto& b = world.bodies();
  for (Index i = 0; i < b.size(); ++i) {
    const Vec3& x = b.position[static_cast<size_t>(i)];
    const double r = world.members().radius[static_cast<size_t>(b.first_member[static_cast<size_t>(i)])];
    const double tol = 0.5 * r;
    const bool in_y = x.y() >= -tol && x.y() <= g.ly + tol;
    const bool in_z = x.z() >= g.z_bottom - tol && x.z() <= z_top + tol;
    const bool in_lower = x.z() <= g.z_mid + r && x.x() >= lower_x0 - tol &&
                          x.x() <= lower_x0 + g.lx + tol;
    const bool in_upper = x.z() >= g.z_mid - r && x.x() >= upper_x0 - tol &&
                          x.x() <= upper_x0 + g.lx + tol;
    if (!(in_y && in_z && (in_lower || in_upper))) ++escaped;
  }
  return escaped;
}

}  // namespace

PeakPick PickPeak(const std::vector<ShearSample>& series, double window_ratio,
                  double sample_interval_ratio) {
  PeakPick p;
  if (series.size() < 2) return p;
  // k = 0 is the state before shearing (no interval average): not part of the pick.
  const size_t first = 1, n = series.size();
  const auto half = static_cast<size_t>(
      std::max(0.0, std::floor(0.5 * window_ratio / sample_interval_ratio + 1e-9)));
  double noise2 = 0.0;
  p.peak_pa = -std::numeric_limits<double>::max();
  p.raw_peak_pa = -std::numeric_limits<double>::max();
  for (size_t k = first; k < n; ++k) {
    const size_t lo = k >= first + half ? k - half : first, hi = std::min(n - 1, k + half);
    double sum = 0.0;
    for (size_t j = lo; j <= hi; ++j) sum += series[j].shear_stress_pa;
    const double smooth = sum / static_cast<double>(hi - lo + 1);
    const double raw = series[k].shear_stress_pa;
    noise2 += (raw - smooth) * (raw - smooth);
    if (smooth > p.peak_pa) {
      p.peak_pa = smooth;
      p.peak_ratio = series[k].shear_ratio;
    }
    p.raw_peak_pa = std::max(p.raw_peak_pa, raw);
  }
  p.noise_pa = std::sqrt(noise2 / static_cast<double>(n - first));
  return p;
}

void SummarizeShearSeries(const DirectShearOptions& o, ShearResult* result) {
  const std::vector<ShearSample>& series = result->series;
  double res_sum = 0.0, dev2 = 0.0, sig_sum = 0.0;
  int res_n = 0, n = 0;
  const PeakPick pick = PickPeak(series, o.peak_window_ratio, o.sample_interval_ratio);
  result->peak_shear_stress_pa = pick.peak_pa;
  result->peak_shear_ratio = pick.peak_ratio;
  result->peak_shear_stress_raw_pa = pick.raw_peak_pa;
  result->shear_stress_noise_pa = pick.noise_pa;
  const double target = result->normal_stress_target_pa;
  for (size_t k = 1; k < series.size(); ++k) {  // k = 0 is the state before shearing
    const ShearSample& p = series[k];
    if (p.shear_ratio >= o.residual_from_ratio - 1e-12) {
      res_sum += p.shear_stress_pa;
      ++res_n;
    }
    const double dev = (p.normal_stress_pa - target) / target;
    dev2 += dev * dev;
    sig_sum += p.normal_stress_pa;
    ++n;
    result->normal_stress_max_deviation =
        std::max(result->normal_stress_max_deviation, std::abs(dev));
    result->max_dilation = std::max(result->max_dilation, p.dilation);
  }
  if (res_n > 0) result->residual_shear_stress_pa = res_sum / res_n;
  if (n > 0) {
    result->normal_stress_rms_deviation = std::sqrt(dev2 / n);
    result->normal_stress_mean_pa = sig_sum / n;
  }
  const double to_deg = 180.0 / std::numbers::pi;
  result->peak_friction_angle_deg = std::atan(result->peak_shear_stress_pa / target) * to_deg;
  result->residual_friction_angle_deg =
      std::atan(result->residual_shear_stress_pa / target) * to_deg;
}

Status ValidateDirectShearOptions(const DirectShearOptions& o) {
  auto positive = [](double v, const char* field, const char* unit) -> Status {
    if (v > 0.0 && std::isfinite(v)) return Status::Ok();
    return InvalidArgument(std::string("direct_shear.") + field + " = " + NumberText(v) +
                           " is outside the allowed range (0, inf) " + unit);
  };
  if (!(o.friction >= 0.0) || !std::isfinite(o.friction)) {
    return InvalidArgument("direct_shear.friction = " + NumberText(o.friction) +
                           " is outside the allowed range [0, inf)");
  }
  if (!(o.wall_friction >= 0.0) || !std::isfinite(o.wall_friction)) {
    return InvalidArgument("direct_shear.wall_friction = " + NumberText(o.wall_friction) +
                           " is outside the allowed range [0, inf)");
  }
  if (Status s = positive(o.shear_velocity_m_s, "shear_velocity_m_s", "m/s"); !s.ok()) return s;
  if (!(o.max_inertial_number >= 0.0 && o.max_inertial_number <= kMaxShearInertialNumber)) {
    return InvalidArgument(
        "direct_shear.max_inertial_number = " + NumberText(o.max_inertial_number) +
        " is outside the allowed range [0, " + NumberText(kMaxShearInertialNumber) +
        "] (0 → shear_velocity_m_s; quasi-static shear needs I ≤ 1e-3)");
  }
  if (!(o.max_shear_ratio > 0.0 && o.max_shear_ratio < 1.0)) {
    return InvalidArgument("direct_shear.max_shear_ratio = " + NumberText(o.max_shear_ratio) +
                           " is outside the allowed range (0, 1)");
  }
  if (!(o.normal_stress_pa >= 0.0) || !std::isfinite(o.normal_stress_pa)) {
    return InvalidArgument("direct_shear.normal_stress_pa = " + NumberText(o.normal_stress_pa) +
                           " is outside the allowed range [0, inf) Pa (0 = specimen's stress)");
  }
  ServoOptions servo = o.servo;
  servo.target_stress_pa = 1.0;  // the target itself is checked above
  if (Status s = ValidateServoOptions(servo, "direct_shear.servo"); !s.ok()) return s;
  if (!(o.rayleigh_fraction > 0.0 && o.rayleigh_fraction <= kMaxRayleighFraction)) {
    return InvalidArgument("direct_shear.rayleigh_fraction = " + NumberText(o.rayleigh_fraction) +
                           " is outside the allowed range (0, " + NumberText(kMaxRayleighFraction) +
                           "]");
  }
  if (o.contact_fraction != 0.0 &&
      !(o.contact_fraction > 0.0 && o.contact_fraction <= kMaxContactFraction)) {
    return InvalidArgument("direct_shear.contact_fraction = " + NumberText(o.contact_fraction) +
                           " is outside the allowed range (0, " + NumberText(kMaxContactFraction) +
                           "]");
  }
  if (!(o.sample_interval_ratio > 0.0 && o.sample_interval_ratio <= o.max_shear_ratio)) {
    return InvalidArgument(
        "direct_shear.sample_interval_ratio = " + NumberText(o.sample_interval_ratio) +
        " is outside the allowed range (0, max_shear_ratio]");
  }
  if (o.snapshot_ratios.size() > kMaxSnapshotRatios) {
    return InvalidArgument("direct_shear.snapshot_ratios: " +
                           std::to_string(o.snapshot_ratios.size()) +
                           " ratios are more than the allowed " +
                           std::to_string(kMaxSnapshotRatios));
  }
  for (double r : o.snapshot_ratios) {
    if (!(r >= 0.0 && r <= o.max_shear_ratio + 1e-12)) {
      return InvalidArgument("direct_shear.snapshot_ratios: " + NumberText(r) +
                             " is outside the allowed range [0, max_shear_ratio]");
    }
  }
  if (!(o.strong_fraction > 0.0 && o.strong_fraction <= 1.0)) {
    return InvalidArgument("direct_shear.strong_fraction = " + NumberText(o.strong_fraction) +
                           " is outside the allowed range (0, 1]");
  }
  if (o.rose_bins < 1 || o.mobilisation_bins < 1) {
    return InvalidArgument("direct_shear.rose_bins and mobilisation_bins must be in [1, inf)");
  }
  if (!(o.peak_window_ratio >= 0.0 && o.peak_window_ratio <= o.max_shear_ratio)) {
    return InvalidArgument("direct_shear.peak_window_ratio = " + NumberText(o.peak_window_ratio) +
                           " is outside the allowed range [0, max_shear_ratio]");
  }
  if (!(o.residual_from_ratio >= 0.0 && o.residual_from_ratio < o.max_shear_ratio)) {
    return InvalidArgument(
        "direct_shear.residual_from_ratio = " + NumberText(o.residual_from_ratio) +
        " is outside the allowed range [0, max_shear_ratio)");
  }
  return Status::Ok();
}

StatusOr<ShearRate> ResolveShearRate(const Specimen& sp, const DirectShearOptions& o) {
  if (sp.bodies.size() == 0 || sp.walls.size() < 2 || sp.body_volume_m3.empty()) {
    return InvalidArgument("direct_shear: the specimen has no bodies or no walls");
  }
  ShearRate r;
  r.height_m = sp.walls[kSpecimenTop].point.z() - sp.walls[kSpecimenBottom].point.z();
  // Number mean of the volume-equivalent diameters d_b = (6 V_b / π)^(1/3): the mean a size
  // distribution by number states (1.5 mm for 1–2 mm), 3–4 % below the d of the mean volume.
  double sum_d = 0.0;
  for (double v : sp.body_volume_m3) sum_d += std::cbrt(6.0 / std::numbers::pi * v);
  r.mean_diameter_m = sum_d / static_cast<double>(sp.body_volume_m3.size());
  r.normal_stress_pa = o.normal_stress_pa > 0.0 ? o.normal_stress_pa : sp.target_stress_pa;
  if (!(r.height_m > 0.0) || !(r.mean_diameter_m > 0.0) || !(r.normal_stress_pa > 0.0) ||
      !(sp.density_kg_m3 > 0.0)) {
    return InvalidArgument(
        "direct_shear: the specimen's height " + NumberText(r.height_m) + " m, mean diameter " +
        NumberText(r.mean_diameter_m) + " m, normal stress " + NumberText(r.normal_stress_pa) +
        " Pa and density " + NumberText(sp.density_kg_m3) + " kg/m3 must all be > 0");
  }
  r.from_inertial_number = o.max_inertial_number > 0.0;
  r.velocity_m_s = r.from_inertial_number
                       ? ShearVelocityForInertialNumber(o.max_inertial_number, r.height_m,
                                                        r.mean_diameter_m, r.normal_stress_pa,
                                                        sp.density_kg_m3)
                       : o.shear_velocity_m_s;
  r.inertial_number = InertialNumber(r.velocity_m_s / r.height_m, r.mean_diameter_m,
                                     r.normal_stress_pa, sp.density_kg_m3);
  return r;
}

std::int64_t ShearStageSteps(double max_shear_ratio, double box_x_m, double velocity_m_s,
                             double time_step_s) {
  const double travel = max_shear_ratio * box_x_m;
  return static_cast<std::int64_t>(std::ceil(travel / (velocity_m_s * time_step_s))) + 2;
}

StatusOr<ShearResult> RunDirectShear(const Specimen& sp, const DirectShearOptions& options) {
  if (Status s = ValidateDirectShearOptions(options); !s.ok()) return s;
  if (sp.bodies.size() == 0 || sp.walls.size() < 2) {
    return InvalidArgument("direct_shear: the specimen has no bodies or no walls");
  }
  // The velocity is fixed here, from the specimen as it is when shearing starts; every later
  // use (recorder, step count, speed guard, result file) sees the one actually used.
  StatusOr<ShearRate> rate = ResolveShearRate(sp, options);
  if (!rate.ok()) return rate.status();
  DirectShearOptions o = options;
  o.shear_velocity_m_s = rate->velocity_m_s;
  const auto start = std::chrono::steady_clock::now();
  BoxGeometry g;
  g.lx = sp.box_x_m;
  g.ly = sp.box_y_m;
  g.z_bottom = sp.walls[kSpecimenBottom].point.z();
  g.z_top = sp.walls[kSpecimenTop].point.z();
  g.z_mid = 0.5 * (g.z_bottom + g.z_top);
  // r_max: the largest body's bounding radius (a clump reaches beyond its largest member).
  double r_max = 0.0;
  for (size_t m = 0; m < sp.members.radius.size(); ++m) {
    r_max = std::max(r_max, sp.members.offset[m].norm() + sp.members.radius[m]);
  }
  g.margin = 2.0 * r_max;
  g.wing_length = o.max_shear_ratio * g.lx + 2.0 * g.margin;

  // Paper §4: "the inter-particle friction coefficient was reset to 0.4". Material 0: particles,
  // material 1: walls (same elastic properties); the particle–wall pair's μ is set directly.
  Material particle = sp.material;
  particle.friction = o.friction;
  Material wall = particle;
  wall.name = sp.material.name + "_wall";
  MaterialTable table({particle, wall});
  if (Status st = table.SetPairFriction(0, 1, o.wall_friction); !st.ok()) return st;
  std::vector<Wall> walls = BuildShearBox(g, 1);

  TimeStepRequest step_request;
  step_request.rayleigh_fraction = o.rayleigh_fraction;
  step_request.rule = o.time_step_rule;
  step_request.contact_fraction = o.contact_fraction;
  // Contact rule: grains meet at up to twice the box and servo speeds and are pressed by up to
  // the normal stress; walls of material 1.
  step_request.load.impact_speed = 2.0 * (o.shear_velocity_m_s + o.servo.max_speed_m_s);
  step_request.load.stress = o.normal_stress_pa > 0.0 ? o.normal_stress_pa : sp.target_stress_pa;
  step_request.load.wall_materials = {1};
  const TimeStepChoice step =
      o.time_step_rule == TimeStepRule::kRayleigh
          ? ChooseTimeStep(RayleighSpheresOf(sp.bodies, sp.members, table, sp.density_kg_m3),
                           step_request)
          : ChooseTimeStep(RayleighSpheresOf(sp.bodies, sp.members, table, sp.density_kg_m3),
                           ContactStepBodiesOf(sp.bodies, sp.members), table, step_request);
  WorldSettings settings;
  settings.gravity = sp.gravity;
  settings.time_step = step.time_step;
  // Blow-up guard. Particles straddling the shear plane are dragged against the edge of the
  // fixed half's side wall and can be flung off it at speeds well above the box's (seen: 2 m/s
  // at 50 mm/s in a frictionless sample), so the guard sits far above any such event.
  settings.max_speed = 100.0 * (o.shear_velocity_m_s + o.servo.max_speed_m_s) + 5.0;
  World world(std::move(table), sp.bodies, sp.members, std::move(walls), settings);

  ShearResult result;
  result.options = o;
  result.options.checkpoints = {};
  result.normal_stress_target_pa = o.normal_stress_pa > 0.0 ? o.normal_stress_pa : sp.target_stress_pa;
  result.bodies = world.bodies().size();
  result.time_step_s = settings.time_step;
  result.rayleigh_fraction = step.rule == TimeStepRule::kRayleigh
                                ? o.rayleigh_fraction
                                : step.time_step / step.rayleigh_time;
  result.time_step_rule = step.Describe();
  result.rate = rate.value();
  result.initial_void_ratio = sp.state.void_ratio;

  ServoOptions servo_options = o.servo;
  servo_options.target_stress_pa = result.normal_stress_target_pa;
  WallServo servo(kShearTop, g.lx * g.ly, servo_options);
  auto recorder = std::make_unique<ShearRecorder>(o, g, sp.density_kg_m3, rate->mean_diameter_m,
                                                  SolidVolume(world.bodies(), sp.density_kg_m3),
                                                  &servo, &result);
  ShearRecorder* rec = recorder.get();
  const std::int64_t steps =
      ShearStageSteps(o.max_shear_ratio, g.lx, o.shear_velocity_m_s, settings.time_step);
  Stage stage("shear", steps);
  double wall_before = 0.0;  // of the attempts before a checkpoint this stage goes on from
  if (const std::shared_ptr<const ShearStageState>& from = o.checkpoints.resume) {
    if (Status st = ContinueWorldFrom(world, from->world, steps, "direct_shear", "specimen");
        !st.ok()) {
      return st;
    }
    servo.Restore(from->servo);
    rec->Restore(*from);
    stage.set_first_step(world.step_count());
    wall_before = from->wall_seconds;
  }
  AddDynamicsElements(stage);
  stage.Add(MakeServoElement(&servo));
  stage.Add(std::move(recorder));
  if (o.checkpoints.enabled()) {
    // After the recorder (the state after a whole step), before the cancellation check (a
    // drain saves first, then stops). Never after the stage's last step.
    stage.Add(MakePeriodic("checkpoint", o.checkpoints.poll_steps,
                           [&o, &servo, rec, &start, wall_before, steps](World& w, std::int64_t) {
      if (rec->finished() || w.step_count() >= steps || !o.checkpoints.due()) return Status::Ok();
      ShearStageState state;
      state.world = w.ExportState();
      state.servo = servo.state();
      rec->SaveState(&state);
      state.wall_seconds =
          wall_before +
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return o.checkpoints.save(state);
    }));
  }
  if (o.cancel != nullptr) stage.Add(MakeCancellationCheck(o.cancel, 200));
  if (o.progress) {
    stage.Add(MakePeriodic("progress", o.progress_interval_steps,
                           [&o, &result, steps](World& w, std::int64_t) {
      LabProgress p;
      p.stage = "shear";
      p.step = w.step_count();
      p.stage_steps_estimate = steps;
      p.time_step_s = w.time_step();
      p.time_s = w.time();
      p.target_stress_pa = result.normal_stress_target_pa;
      if (!result.series.empty()) {
        const ShearSample& last = result.series.back();
        p.shear_ratio = last.shear_ratio;
        p.shear_stress_pa = last.shear_stress_pa;
        p.normal_stress_pa = last.normal_stress_pa;
        p.void_ratio = last.void_ratio;
      }
      p.fraction = std::clamp(p.shear_ratio / o.max_shear_ratio, 0.0, 1.0);
      o.progress(w, p);
      return Status::Ok();
    }));
  }
  Status s = stage.Run(world);
  if (!s.ok()) return s;
  if (rec->has_peak()) result.snapshots.push_back(rec->take_peak());

  SummarizeShearSeries(o, &result);
  const double displacement =
      result.series.empty() ? 0.0 : result.series.back().displacement_m;
  result.escaped_bodies = CountEscaped(world, g, o.moving_half, displacement);
  result.steps = world.step_count();
  result.wall_seconds =
      wall_before +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace graindem
