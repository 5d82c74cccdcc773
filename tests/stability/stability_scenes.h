// Small scenes and measurements shared by the stability suite (tests/stability) and the
// run-time-against-error benchmarks (bench/accuracy_*.cc, bench/scaling_bench.cc): binary
// impacts with measured restitution, a closed box of spheres with its total energy (kinetic +
// elastic Hertz energy stored in the contacts), rods of member spheres, a settled bed.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "engine/core/status.h"
#include "engine/physics/time_step.h"
#include "engine/physics/world.h"

namespace graindem::stability {

// The paper's soft sand material (E = 5e7 Pa) and a stiff one (E = 1e11 Pa, stiffer than quartz).
inline Material Paper(double restitution, double friction) {
  return Material{"paper", 5e7, 0.15, restitution, friction, 0.0};
}
inline Material Stiff(double restitution, double friction) {
  return Material{"stiff", 1e11, 0.15, restitution, friction, 0.0};
}

inline constexpr double kDensity = 2600.0;  // [kg/m³]

inline double SphereMass(double radius) {
  return kDensity * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

inline Wall Plane(const Vec3& point, const Vec3& normal, const char* name) {
  Wall w;
  w.name = name;
  w.kind = WallKind::kPlane;
  w.point = point;
  w.normal = normal.normalized();
  return w;
}

// Six planes bounding [0, size]³, normals inwards.
inline std::vector<Wall> ClosedBox(double size) {
  return {Plane(Vec3(0, 0, 0), Vec3::UnitX(), "x-"), Plane(Vec3(size, 0, 0), -Vec3::UnitX(), "x+"),
          Plane(Vec3(0, 0, 0), Vec3::UnitY(), "y-"), Plane(Vec3(0, size, 0), -Vec3::UnitY(), "y+"),
          Plane(Vec3(0, 0, 0), Vec3::UnitZ(), "z-"), Plane(Vec3(0, 0, size), -Vec3::UnitZ(), "z+")};
}

// Elastic energy stored in the contacts of the last force computation [J]: for the Hertz law
// Fn = 4/3 Y* √R* δ^{3/2}, U = 8/15 Y* √R* δ^{5/2} (walls: R* = R).
inline double ContactElasticEnergy(const World& world) {
  double u = 0.0;
  const MemberSpheres& m = world.members();
  for (const ContactRecord& c : world.Contacts()) {
    const double ri = m.radius[c.i];
    double r_eff = ri;
    int other_material = 0;
    if (c.j >= 0) {
      const double rj = m.radius[c.j];
      r_eff = ri * rj / (ri + rj);
      other_material = m.material[c.j];
    } else {
      other_material = world.walls()[static_cast<size_t>(-1 - c.j)].material;
    }
    const double y_eff = world.materials().pair(m.material[c.i], other_material).y_eff;
    u += 8.0 / 15.0 * y_eff * std::sqrt(r_eff) * std::pow(c.overlap, 2.5);
  }
  return u;
}

inline double TotalEnergy(const World& world) {
  double potential = 0.0;
  const Vec3 g = world.settings().gravity;
  for (Index b = 0; b < world.bodies().size(); ++b) {
    potential -= world.bodies().mass[b] * g.dot(world.bodies().position[b]);
  }
  return world.TranslationalKineticEnergy() + world.RotationalKineticEnergy() +
         ContactElasticEnergy(world) + potential;
}

// Runs up to `steps` steps; stops at the first failure.
inline Status RunSteps(World& world, std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) {
    if (Status st = world.Step(); !st.ok()) return st;
  }
  return Status::Ok();
}

inline bool AllFinite(const World& world) {
  const Bodies& b = world.bodies();
  for (Index i = 0; i < b.size(); ++i) {
    if (!b.position[i].allFinite() || !b.velocity[i].allFinite() ||
        !b.angular_velocity[i].allFinite()) {
      return false;
    }
  }
  return true;
}

// ---- binary impacts ------------------------------------------------------------------------

struct ImpactOptions {
  Material material = Paper(0.5, 0.0);
  double radius_i = 1e-3;       // [m]
  double radius_j = 1e-3;       // [m]; ignored for a wall impact
  bool wall = false;            // sphere i onto a floor plane instead of onto sphere j
  double normal_speed = 1.0;    // relative approach speed [m/s]
  double tangential_speed = 0.0;  // relative sliding speed at first touch [m/s]
  double rayleigh_fraction = 0.1;  // of the smaller sphere's Rayleigh time
  double max_speed = 0.0;       // blow-up guard [m/s]; 0 → 10 × the impact speed + 1 m/s
  // Extra gap, in steps of approach: shifts the instant of first touch within a step, so
  // discretisation errors can be averaged over the phase.
  double gap_phase = 0.0;
};

struct ImpactResult {
  Status status;
  double restitution = 0.0;      // −vn,after / vn,before of the relative velocity
  double max_overlap = 0.0;      // [m]
  double contact_time = 0.0;     // [s]
  double time_step = 0.0;        // [s]
  std::int64_t steps = 0;
  double wall_seconds = 0.0;
};

// Head-on (plus sliding) impact with zero total momentum, from a gap of 1 % of radius_i.
inline ImpactResult BinaryImpact(const ImpactOptions& o) {
  ImpactResult out;
  const double r_small = o.wall ? o.radius_i : std::min(o.radius_i, o.radius_j);
  const Material& mat = o.material;
  const double t_r = RayleighTime(r_small, kDensity, mat.youngs_modulus_pa, mat.poisson_ratio);
  out.time_step = o.rayleigh_fraction * t_r;
  const double gap = 0.01 * o.radius_i + o.gap_phase * o.normal_speed * out.time_step;
  Bodies bodies;
  MemberSpheres members;
  std::vector<Wall> walls;
  const Vec3 vt(0, o.tangential_speed, 0);
  if (o.wall) {
    AddSphereBody(bodies, members, Vec3(0, 0, o.radius_i + gap), Vec3(0, o.tangential_speed, -o.normal_speed),
                  Vec3::Zero(), o.radius_i, kDensity, 0);
    walls.push_back(Plane(Vec3::Zero(), Vec3::UnitZ(), "floor"));
  } else {
    const double mi = SphereMass(o.radius_i), mj = SphereMass(o.radius_j);
    const double wi = mj / (mi + mj), wj = mi / (mi + mj);
    AddSphereBody(bodies, members, Vec3(0, 0, o.radius_i + o.radius_j + gap),
                  Vec3(0, wi * o.tangential_speed, -wi * o.normal_speed), Vec3::Zero(), o.radius_i,
                  kDensity, 0);
    AddSphereBody(bodies, members, Vec3::Zero(), Vec3(0, -wj * o.tangential_speed, wj * o.normal_speed),
                  Vec3::Zero(), o.radius_j, kDensity, 0);
  }
  WorldSettings settings;
  settings.time_step = out.time_step;
  settings.max_speed = o.max_speed > 0.0 ? o.max_speed
                                         : 10.0 * std::hypot(o.normal_speed, o.tangential_speed) + 1.0;
  World world(MaterialTable({mat}), std::move(bodies), std::move(members), std::move(walls), settings);
  auto normal_gap = [&]() {
    const Bodies& b = world.bodies();
    return o.wall ? b.position[0].z() - o.radius_i
                  : (b.position[0] - b.position[1]).norm() - o.radius_i - o.radius_j;
  };
  auto normal_velocity = [&]() {
    const Bodies& b = world.bodies();
    if (o.wall) return b.velocity[0].z();
    const Vec3 n = (b.position[0] - b.position[1]).normalized();
    return (b.velocity[0] - b.velocity[1]).dot(n);
  };
  const double v_before = normal_velocity();
  // Enough steps for the approach and a contact of up to 20 elastic Hertz contact times.
  const double m_eff = o.wall ? SphereMass(o.radius_i)
                              : SphereMass(o.radius_i) * SphereMass(o.radius_j) /
                                    (SphereMass(o.radius_i) + SphereMass(o.radius_j));
  const double r_eff = o.wall ? o.radius_i : o.radius_i * o.radius_j / (o.radius_i + o.radius_j);
  const double y_eff = world.materials().pair(0, 0).y_eff;
  const double budget = gap / o.normal_speed + 20.0 * HertzContactTime(m_eff, r_eff, y_eff, o.normal_speed);
  const auto cap = static_cast<std::int64_t>(budget / out.time_step) + 100;
  const auto start = std::chrono::steady_clock::now();
  bool touched = false;
  double first_touch = 0.0;
  for (std::int64_t s = 0; s < cap; ++s) {
    out.status = world.Step();
    ++out.steps;
    if (!out.status.ok()) break;
    const double g = normal_gap();
    if (g < 0.0) {
      if (!touched) first_touch = world.time();
      touched = true;
      out.max_overlap = std::max(out.max_overlap, -g);
    } else if (touched) {
      out.contact_time = world.time() - first_touch;
      break;
    }
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.restitution = -normal_velocity() / v_before;
  if (out.status.ok() && !AllFinite(world)) out.status = Internal("non-finite state without an error");
  return out;
}

// ---- a closed box of spheres ---------------------------------------------------------------

struct BoxOptions {
  Material material = Paper(1.0, 0.0);
  int per_side = 4;                // spheres on a per_side³ lattice
  double radius = 1e-3;            // [m]
  double radius_ratio = 1.0;       // radii uniform in [radius/ratio, radius] (by number)
  double spacing = 2.2e-3;         // lattice spacing [m]
  double speed = 1.0;              // rms speed of the random initial velocities [m/s]
  double rayleigh_fraction = 0.1;  // of the smallest sphere's Rayleigh time
  Vec3 gravity = Vec3::Zero();
  double rolling_friction = 0.0;   // CDT μr; > 0 switches rolling resistance on
  unsigned seed = 1;
};

// Spheres on a lattice in a closed box of side per_side × spacing, random velocities (zero mean).
inline World BoxOfSpheres(const BoxOptions& o) {
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> n01(0.0, o.speed / std::sqrt(3.0));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Bodies bodies;
  MemberSpheres members;
  double r_min = o.radius;
  const double size = o.per_side * o.spacing;
  for (int i = 0; i < o.per_side; ++i) {
    for (int j = 0; j < o.per_side; ++j) {
      for (int k = 0; k < o.per_side; ++k) {
        const double r = o.radius_ratio == 1.0
                             ? o.radius
                             : o.radius / o.radius_ratio +
                                   u01(rng) * (o.radius - o.radius / o.radius_ratio);
        r_min = std::min(r_min, r);
        const Vec3 x = (Vec3(i, j, k) + Vec3::Constant(0.5)) * o.spacing;
        AddSphereBody(bodies, members, x, Vec3(n01(rng), n01(rng), n01(rng)), Vec3::Zero(), r,
                      kDensity, 0);
      }
    }
  }
  WorldSettings settings;
  settings.gravity = o.gravity;
  settings.time_step = o.rayleigh_fraction * RayleighTime(r_min, kDensity, o.material.youngs_modulus_pa,
                                                          o.material.poisson_ratio);
  settings.max_speed = 10.0 * (3.0 * o.speed + std::sqrt(2.0 * o.gravity.norm() * size)) + 1.0;
  Material material = o.material;
  if (o.rolling_friction > 0.0) {
    material.rolling_friction = o.rolling_friction;
    settings.rolling_resistance = true;
  }
  return World(MaterialTable({material}), std::move(bodies), std::move(members), ClosedBox(size),
               settings);
}

// ---- rods (very elongated clumps) ----------------------------------------------------------

struct RodShape {
  std::vector<Vec3> offsets;  // along the body x axis, centred
  std::vector<double> radii;
  double mass = 0.0, volume = 0.0;
  Vec3 inertia = Vec3::Zero();
};

// `count` member spheres of `radius`, centres `pitch` apart on a line: a spherocylinder of
// length (count − 1) pitch + 2 radius. Mass and inertia of that spherocylinder (cylinder plus
// two hemispherical caps), as a shape template would supply them.
inline RodShape Rod(int count, double radius, double pitch) {
  RodShape s;
  const double length = (count - 1) * pitch;  // cylinder part
  for (int m = 0; m < count; ++m) {
    s.offsets.emplace_back((m - 0.5 * (count - 1)) * pitch, 0.0, 0.0);
    s.radii.push_back(radius);
  }
  const double pi = std::numbers::pi;
  const double v_cyl = pi * radius * radius * length;
  const double v_caps = 4.0 / 3.0 * pi * radius * radius * radius;
  const double m_cyl = kDensity * v_cyl, m_caps = kDensity * v_caps;
  s.volume = v_cyl + v_caps;
  s.mass = m_cyl + m_caps;
  const double axial = 0.5 * m_cyl * radius * radius + 0.4 * m_caps * radius * radius;
  // Caps: a sphere of mass m_caps split in two halves whose centroids sit 3r/8 beyond the ends.
  const double h = 0.5 * length;
  const double caps_transverse =
      m_caps * (0.4 * radius * radius + h * h + 0.75 * h * radius);
  const double transverse = m_cyl * (radius * radius / 4.0 + length * length / 12.0) + caps_transverse;
  s.inertia = Vec3(axial, transverse, transverse);
  return s;
}

}  // namespace graindem::stability
