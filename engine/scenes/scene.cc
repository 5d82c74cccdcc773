#include "engine/scenes/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "engine/core/number_text.h"
#include "engine/physics/time_step.h"

namespace graindem {
namespace {

std::string Idx(const char* what, size_t i) { return std::string(what) + "[" + std::to_string(i) + "]"; }

Status Positive(double v, const std::string& field, const char* unit) {
  if (v > 0.0 && std::isfinite(v)) return Status::Ok();
  return InvalidArgument(field + " = " + NumberText(v) + " is outside the allowed range (0, inf) " +
                         unit);
}

// A finite value in [0, inf) (NaN fails: every comparison with it is false).
Status NonNegative(double v, const std::string& field, const char* unit) {
  if (v >= 0.0 && std::isfinite(v)) return Status::Ok();
  return InvalidArgument(field + " = " + NumberText(v) + " is outside the allowed range [0, inf) " +
                         unit);
}

Status Finite(const Vec3& v, const std::string& field) {
  if (v.allFinite()) return Status::Ok();
  return InvalidArgument(field + " must be finite");
}

// The ranges every scene must stay in: far beyond any granular laboratory, and tight enough
// that a run cannot overflow to inf within its step limit (a non-finite position is undefined
// behaviour in the neighbour grid).
constexpr double kMaxCoordinate = 1e3;      // |position|, |wall point| [m]
constexpr double kMaxSpeed = 1e3;           // |velocity| of bodies and walls [m/s]
constexpr double kMaxAngularSpeed = 1e6;    // [rad/s]
constexpr double kMaxGravity = 1e4;         // |g| [m/s2], about 1000 g
constexpr double kMaxRadius = 10.0;         // sphere and member radius [m]
constexpr double kMaxDensity = 1e6;         // [kg/m3]
constexpr double kMaxSpeedLimit = 1e5;      // max_speed_m_s [m/s]

// Finite with magnitude at most `max`.
Status Bounded(const Vec3& v, double max, const std::string& field, const char* unit) {
  const double n = v.norm();
  if (v.allFinite() && n <= max) return Status::Ok();
  return InvalidArgument(field + " = (" + NumberText(v.x()) + ", " + NumberText(v.y()) + ", " + NumberText(v.z()) +
                         ") has magnitude " + NumberText(n) + ", outside the allowed range [0, " +
                         NumberText(max) + "] " + unit);
}

Status AtMost(double v, double max, const std::string& field, const char* unit) {
  if (v <= max) return Status::Ok();
  return InvalidArgument(field + " = " + NumberText(v) + " is outside the allowed range (0, " + NumberText(max) +
                         "] " + unit);
}

Status UnitVector(const Vec3& v, const std::string& field) {
  const double n = v.norm();
  if (std::isfinite(n) && n > 0.0) return Status::Ok();
  return InvalidArgument(field + " must be a non-zero finite vector");
}

}  // namespace

Status ValidateScene(const SceneDescription& scene) {
  if (scene.materials.empty()) return InvalidArgument("materials: at least one material is required");
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    if (Status s = ValidateMaterial(scene.materials[i], Idx("materials", i)); !s.ok()) return s;
  }
  const auto n_mat = static_cast<Index>(scene.materials.size());
  for (size_t i = 0; i < scene.spheres.size(); ++i) {
    const SphereSpec& b = scene.spheres[i];
    const std::string at = Idx("bodies", i);
    if (Status s = Positive(b.radius, at + ".radius_m", "m"); !s.ok()) return s;
    if (Status s = AtMost(b.radius, kMaxRadius, at + ".radius_m", "m"); !s.ok()) return s;
    if (Status s = Positive(b.density, at + ".density_kg_m3", "kg/m3"); !s.ok()) return s;
    if (Status s = AtMost(b.density, kMaxDensity, at + ".density_kg_m3", "kg/m3"); !s.ok()) return s;
    if (Status s = Bounded(b.position, kMaxCoordinate, at + ".position_m", "m"); !s.ok()) return s;
    if (Status s = Bounded(b.velocity, kMaxSpeed, at + ".velocity_m_s", "m/s"); !s.ok()) return s;
    if (Status s = Bounded(b.angular_velocity, kMaxAngularSpeed, at + ".angular_velocity_rad_s",
                           "rad/s");
        !s.ok()) {
      return s;
    }
    if (b.material < 0 || b.material >= n_mat) {
      return InvalidArgument(at + ".material does not name a defined material");
    }
  }
  for (size_t t = 0; t < scene.clump_types.size(); ++t) {
    const ClumpType& c = scene.clump_types[t];
    const std::string at = Idx("clump_types", t);
    if (c.member_offsets.empty() || c.member_offsets.size() != c.member_radii.size()) {
      return InvalidArgument(at + ".members: a clump type needs at least one member sphere");
    }
    if (Status s = Positive(c.mass, at + ".mass_kg", "kg"); !s.ok()) return s;
    if (Status s = Positive(c.volume, at + ".volume_m3", "m3"); !s.ok()) return s;
    const Vec3& i = c.principal_inertia;
    for (int k = 0; k < 3; ++k) {
      if (!(i[k] > 0.0) || !std::isfinite(i[k])) {
        return InvalidArgument(at + ".principal_inertia_kg_m2." + std::string(1, "xyz"[k]) + " = " +
                               NumberText(i[k]) + " is outside the allowed range (0, inf) kg m2");
      }
    }
    // Moments of a real body obey the triangle inequality: I1 + I2 ≥ I3 for every ordering.
    for (int k = 0; k < 3; ++k) {
      if (i[(k + 1) % 3] + i[(k + 2) % 3] < i[k] * (1.0 - 1e-12)) {
        return InvalidArgument(at + ".principal_inertia_kg_m2 = (" + NumberText(i.x()) + ", " +
                               NumberText(i.y()) + ", " + NumberText(i.z()) +
                               ") violates the triangle inequality I1 + I2 >= I3 of a rigid body");
      }
    }
    // A member far outside the body the mass and inertia describe is an input error: the size
    // implied by them is √(5 I_max / 2m) (the radius of a sphere of that mass and moment).
    const double size = std::sqrt(2.5 * i.maxCoeff() / c.mass);
    for (size_t m = 0; m < c.member_offsets.size(); ++m) {
      const std::string mat = at + ".members[" + std::to_string(m) + "]";
      if (Status s = Positive(c.member_radii[m], mat + ".radius_m", "m"); !s.ok()) return s;
      if (Status s = AtMost(c.member_radii[m], kMaxRadius, mat + ".radius_m", "m"); !s.ok()) return s;
      if (Status s = Finite(c.member_offsets[m], mat + ".offset_m"); !s.ok()) return s;
      const double reach = c.member_offsets[m].norm() + c.member_radii[m];
      if (reach > 3.0 * size) {
        return InvalidArgument(mat + " reaches " + NumberText(reach) +
                               " m from the centre of mass, more than 3 x the size " +
                               NumberText(size) +
                               " m implied by mass_kg and principal_inertia_kg_m2");
      }
    }
  }
  for (size_t i = 0; i < scene.clumps.size(); ++i) {
    const ClumpSpec& c = scene.clumps[i];
    const std::string at = Idx("clumps", i);
    if (c.type < 0 || c.type >= static_cast<Index>(scene.clump_types.size())) {
      return InvalidArgument(at + ".type does not name a defined clump type");
    }
    if (c.material < 0 || c.material >= n_mat) {
      return InvalidArgument(at + ".material does not name a defined material");
    }
    if (Status s = Bounded(c.position, kMaxCoordinate, at + ".position_m", "m"); !s.ok()) return s;
    if (Status s = Bounded(c.velocity, kMaxSpeed, at + ".velocity_m_s", "m/s"); !s.ok()) return s;
    if (Status s = Bounded(c.angular_velocity, kMaxAngularSpeed, at + ".angular_velocity_rad_s",
                           "rad/s");
        !s.ok()) {
      return s;
    }
    const double qn = c.orientation.coeffs().norm();
    if (!(qn > 0.0) || !std::isfinite(qn)) {
      return InvalidArgument(at + ".orientation must be a non-zero finite quaternion");
    }
  }
  // Two bodies with one centre have no contact normal (0/0): the first step would turn them
  // into NaN. Exact duplicates (a copied list entry) are found in O(n) by hashing the centres.
  {
    struct Hash {
      size_t operator()(const Vec3& v) const {
        size_t h = 0;
        for (int k = 0; k < 3; ++k) h = h * 1000003u ^ std::hash<double>{}(v[k] + 0.0);
        return h;
      }
    };
    struct Equal {
      bool operator()(const Vec3& a, const Vec3& b) const { return a == b; }
    };
    std::unordered_map<Vec3, std::string, Hash, Equal> centres;
    centres.reserve(scene.spheres.size() + scene.clumps.size());
    auto place = [&](const Vec3& p, const std::string& at) -> Status {
      auto [it, fresh] = centres.emplace(p, at);
      if (fresh) return Status::Ok();
      return InvalidArgument(at + ".position_m = (" + NumberText(p.x()) + ", " + NumberText(p.y()) + ", " +
                             NumberText(p.z()) + ") m is the centre of " + it->second +
                             " too: two bodies cannot share a centre");
    };
    for (size_t i = 0; i < scene.spheres.size(); ++i) {
      if (Status s = place(scene.spheres[i].position, Idx("bodies", i)); !s.ok()) return s;
    }
    for (size_t i = 0; i < scene.clumps.size(); ++i) {
      if (Status s = place(scene.clumps[i].position, Idx("clumps", i)); !s.ok()) return s;
    }
  }
  for (size_t i = 0; i < scene.walls.size(); ++i) {
    const Wall& w = scene.walls[i];
    const std::string at = Idx("walls", i);
    if (Status s = Bounded(w.point, kMaxCoordinate, at + ".point", "m"); !s.ok()) return s;
    if (Status s = UnitVector(w.normal, at + ".normal"); !s.ok()) return s;
    if (Status s = Bounded(w.velocity, kMaxSpeed, at + ".velocity_m_s", "m/s"); !s.ok()) return s;
    if (w.material < 0 || w.material >= n_mat) {
      return InvalidArgument(at + ".material does not name a defined material");
    }
    if (w.kind == WallKind::kPlate) {
      if (Status s = UnitVector(w.axis_u, at + ".plate.axis_u"); !s.ok()) return s;
      if (std::abs(w.axis_u.normalized().dot(w.normal.normalized())) > 1e-9) {
        return InvalidArgument(at + ".plate.axis_u must be perpendicular to the normal");
      }
      if (Status s = Positive(w.half_u, at + ".plate.half_size_u_m", "m"); !s.ok()) return s;
      if (Status s = Positive(w.half_v, at + ".plate.half_size_v_m", "m"); !s.ok()) return s;
    }
  }
  if (Status s = Bounded(scene.gravity, kMaxGravity, "gravity_m_s2", "m/s2"); !s.ok()) return s;
  if (Status s = Positive(scene.duration, "duration_s", "s"); !s.ok()) return s;
  if (scene.time_step != 0.0) {
    if (Status s = Positive(scene.time_step, "time_step.dt_s", "s"); !s.ok()) return s;
  }
  if (scene.rayleigh_fraction != 0.0 &&
      !(scene.rayleigh_fraction > 0.0 && scene.rayleigh_fraction <= kMaxRayleighFraction)) {
    return InvalidArgument("time_step.rayleigh_fraction = " + NumberText(scene.rayleigh_fraction) +
                           " is outside the allowed range (0, " + NumberText(kMaxRayleighFraction) +
                           "]");
  }
  if (scene.contact_fraction != 0.0 &&
      !(scene.contact_fraction > 0.0 && scene.contact_fraction <= kMaxContactFraction)) {
    return InvalidArgument("time_step.contact_fraction = " + NumberText(scene.contact_fraction) +
                           " is outside the allowed range (0, " + NumberText(kMaxContactFraction) +
                           "]");
  }
  if (Status s = NonNegative(scene.output.timeseries_interval, "output.timeseries_interval_s", "s");
      !s.ok()) {
    return s;
  }
  if (Status s = NonNegative(scene.output.trajectory_interval, "output.trajectory_interval_s", "s");
      !s.ok()) {
    return s;
  }
  // A skin far above the sphere size lists every sphere with every other (n² pairs): the bound
  // is 4 × the largest radius, well above any useful skin (default: half the smallest radius).
  double r_max = 0.0;
  for (const SphereSpec& b : scene.spheres) r_max = std::max(r_max, b.radius);
  for (const ClumpType& t : scene.clump_types) {
    for (double r : t.member_radii) r_max = std::max(r_max, r);
  }
  const double skin_max =
      r_max > 0.0 ? 4.0 * r_max : std::numeric_limits<double>::max();  // no spheres: any finite
  if (!(scene.neighbor_skin >= 0.0 && scene.neighbor_skin <= skin_max)) {
    return InvalidArgument("neighbor_skin_m = " + NumberText(scene.neighbor_skin) +
                           " is outside the allowed range [0, " + NumberText(skin_max) +
                           "] m (4 x the largest sphere radius; 0 = half the smallest radius)");
  }
  if (Status s = NonNegative(scene.max_speed, "max_speed_m_s", "m/s"); !s.ok()) return s;
  if (Status s = AtMost(scene.max_speed, kMaxSpeedLimit, "max_speed_m_s", "m/s"); !s.ok()) return s;
  return Status::Ok();
}

namespace {

// The speeds a scene starts with: the fastest body (rotation included: ω × its reach), the
// fastest wall, and a free fall across the scene's extent.
struct SceneSpeeds {
  double body = 0.0;  // [m/s]
  double wall = 0.0;
  double fall = 0.0;
};

SceneSpeeds MeasureSceneSpeeds(const SceneDescription& scene) {
  SceneSpeeds s;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = -lo;
  for (const SphereSpec& b : scene.spheres) {
    s.body = std::max(s.body, b.velocity.norm() + b.angular_velocity.norm() * b.radius);
    lo = lo.cwiseMin(b.position);
    hi = hi.cwiseMax(b.position);
  }
  for (const ClumpSpec& k : scene.clumps) {
    double reach = 0.0;
    const ClumpType& t = scene.clump_types[static_cast<size_t>(k.type)];
    for (size_t m = 0; m < t.member_offsets.size(); ++m) {
      reach = std::max(reach, t.member_offsets[m].norm() + t.member_radii[m]);
    }
    s.body = std::max(s.body, k.velocity.norm() + k.angular_velocity.norm() * reach);
    lo = lo.cwiseMin(k.position);
    hi = hi.cwiseMax(k.position);
  }
  for (const Wall& w : scene.walls) s.wall = std::max(s.wall, w.velocity.norm());
  const double extent = scene.spheres.empty() && scene.clumps.empty() ? 0.0 : (hi - lo).norm();
  s.fall = std::sqrt(2.0 * scene.gravity.norm() * extent);
  return s;
}

// The largest relative normal speed of an impact the scene can produce: two bodies, each at the
// largest initial speed (rotation included) plus the fall over the scene's extent, against each
// other, or one against the fastest wall.
double SceneImpactSpeed(const SceneDescription& scene) {
  const SceneSpeeds s = MeasureSceneSpeeds(scene);
  return 2.0 * (s.body + s.fall) + s.wall;
}

}  // namespace

StatusOr<TimeStepChoice> ChooseTimeStep(const SceneDescription& scene) {
  // Bodies in scene order (spheres, then clumps), members in body order, as BuildWorld adds them.
  std::vector<RayleighSphere> spheres;
  std::vector<ContactStepBody> kinds;  // contact rule: each sphere, then one per clump type
  Index body = 0, member = 0;
  for (const SphereSpec& b : scene.spheres) {
    const Material& m = scene.materials[static_cast<size_t>(b.material)];
    if (scene.time_step_rule != TimeStepRule::kRayleigh) {
      ContactStepBody k;
      k.mass = b.density * 4.0 / 3.0 * std::numbers::pi * b.radius * b.radius * b.radius;
      k.inertia = Vec3::Constant(0.4 * k.mass * b.radius * b.radius);
      k.offsets = {Vec3::Zero()};
      k.radii = {b.radius};
      k.material = b.material;
      k.body = body;
      k.first_member = member;
      kinds.push_back(std::move(k));
    }
    spheres.push_back({b.radius, b.density, m.youngs_modulus_pa, m.poisson_ratio, body++, member++});
  }
  std::vector<Index> kind_of_type(scene.clump_types.size(), -1);
  for (const ClumpSpec& k : scene.clumps) {
    const ClumpType& t = scene.clump_types[static_cast<size_t>(k.type)];
    const Material& m = scene.materials[static_cast<size_t>(k.material)];
    const double density = t.mass / t.volume;
    if (scene.time_step_rule != TimeStepRule::kRayleigh) {
      Index& kind = kind_of_type[static_cast<size_t>(k.type)];
      // One kind per (type, material); a type used with two materials gets one kind per use.
      if (kind >= 0 && kinds[static_cast<size_t>(kind)].material == k.material) {
        ++kinds[static_cast<size_t>(kind)].count;
      } else {
        ContactStepBody c;
        c.mass = t.mass;
        c.inertia = t.principal_inertia;
        c.offsets = t.member_offsets;
        c.radii = t.member_radii;
        c.material = k.material;
        c.body = body;
        c.first_member = member;
        kind = static_cast<Index>(kinds.size());
        kinds.push_back(std::move(c));
      }
    }
    for (double r : t.member_radii) {
      spheres.push_back({r, density, m.youngs_modulus_pa, m.poisson_ratio, body, member++});
    }
    ++body;
  }
  TimeStepRequest request;
  request.time_step = scene.time_step;
  request.rayleigh_fraction = scene.rayleigh_fraction;
  // No spheres: nothing constrains the step; use the given one or 1/1000 of the duration.
  request.fallback_step = scene.duration / 1000.0;
  request.rule = scene.time_step_rule;
  request.contact_fraction = scene.contact_fraction;
  if (scene.time_step_rule == TimeStepRule::kRayleigh) {
    const TimeStepChoice c = ChooseTimeStep(spheres, request);
    if (c.given && c.limiting_member >= 0 && c.fraction > kMaxRayleighFraction &&
        !scene.force_time_step) {
      return InvalidArgument("time_step.dt_s = " + NumberText(c.time_step) + " s is " +
                             NumberText(c.fraction) + " of the smallest Rayleigh time (" +
                             NumberText(c.rayleigh_time) + " s); the stable range is (0, " +
                             NumberText(kMaxRayleighFraction) + " t_R] = (0, " +
                             NumberText(kMaxRayleighFraction * c.rayleigh_time) +
                             "] s. Set time_step.force = true to run anyway");
    }
    return c;
  }
  request.load.impact_speed = SceneImpactSpeed(scene);
  for (const Wall& w : scene.walls) request.load.wall_materials.push_back(w.material);
  const TimeStepChoice c = ChooseTimeStep(spheres, kinds, MaterialTable(scene.materials), request);
  if (c.given && c.rule == TimeStepRule::kRayleigh && c.limiting_member >= 0 &&
      c.fraction > kMaxRayleighFraction && !scene.force_time_step) {
    return InvalidArgument("time_step.dt_s = " + NumberText(c.time_step) + " s is " +
                           NumberText(c.fraction) + " of the smallest Rayleigh time (" +
                           NumberText(c.rayleigh_time) + " s); the stable range is (0, " +
                           NumberText(kMaxRayleighFraction) + " t_R] = (0, " +
                           NumberText(kMaxRayleighFraction * c.rayleigh_time) +
                           "] s. Set time_step.force = true to run anyway");
  }
  if (c.given && c.rule == TimeStepRule::kContact && c.fraction > kMaxContactFraction &&
      !scene.force_time_step) {
    return InvalidArgument(
        "time_step.dt_s = " + NumberText(c.time_step) + " s is " + NumberText(c.fraction) +
        " of the stiffest contact's critical step t_crit (" + NumberText(c.contact.critical_step) +
        " s, contact rule); the stable range "
        "is (0, " +
        NumberText(kMaxContactFraction) + " t_crit] = (0, " +
        NumberText(kMaxContactFraction * c.contact.critical_step) +
        "] s. Set time_step.force = true to run anyway");
  }
  return c;
}

double ChooseSpeedLimit(const SceneDescription& scene) {
  if (scene.max_speed > 0.0) return scene.max_speed;
  const SceneSpeeds s = MeasureSceneSpeeds(scene);
  return 10.0 * (std::max(s.body, s.wall) + s.fall) + 1.0;
}

StatusOr<World> BuildWorld(const SceneDescription& scene) {
  if (Status s = ValidateScene(scene); !s.ok()) return s;
  StatusOr<TimeStepChoice> dt = ChooseTimeStep(scene);
  if (!dt.ok()) return dt.status();
  Bodies bodies;
  MemberSpheres members;
  for (const SphereSpec& b : scene.spheres) {
    AddSphereBody(bodies, members, b.position, b.velocity, b.angular_velocity, b.radius, b.density,
                  b.material);
  }
  for (const ClumpSpec& c : scene.clumps) {
    const ClumpType& t = scene.clump_types[static_cast<size_t>(c.type)];
    AddClumpBody(bodies, members, c.position, c.velocity, c.angular_velocity,
                 c.orientation.normalized(), t.mass, t.volume, t.principal_inertia,
                 t.member_offsets, t.member_radii, c.material);
  }
  std::vector<Wall> walls = scene.walls;
  for (Wall& w : walls) {
    w.normal.normalize();
    if (w.kind == WallKind::kPlate) w.axis_u.normalize();
  }
  WorldSettings settings;
  settings.gravity = scene.gravity;
  settings.time_step = dt->time_step;
  settings.neighbor_skin = scene.neighbor_skin;
  settings.limit_force = scene.limit_force;
  settings.rolling_resistance = scene.rolling_resistance;
  settings.max_speed = ChooseSpeedLimit(scene);
  return World(MaterialTable(scene.materials), std::move(bodies), std::move(members),
               std::move(walls), settings);
}

}  // namespace graindem
