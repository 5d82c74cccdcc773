// Hertz–Mindlin contact with tangential history: exactly LIGGGHTS 3.8
// `pair_style gran model hertz tangential history` (defaults: tangential damping on,
// limitForce off) and, optionally, `rolling_friction cdt`. Formulas, with i the first and j the
// second surface, en the unit normal from j to i, δn the overlap (docs/engine.md):
//   Sn = 2Y*√(R*δn), St = 8G*√(R*δn), kn = 4/3 Y*√(R*δn), kt = St
//   γn = −2√(5/6) β √(Sn m*), γt = −2√(5/6) β √(St m*)
//   Fn = kn δn − γn vn                      (vn = vr·en < 0 when approaching)
//   shear += vt dt, projected on the tangent plane; Ft = −kt shear
//   |Ft| > μ|Fn|: Ft scaled to μ|Fn|, shear = −Ft/kt;  otherwise Ft −= γt vt
//   torque_i = −cri (en × Ft), torque_j = −crj (en × Ft), cr = r − δn/2
//   rolling (CDT): Mr = μr kn δn R* ω_rel/|ω_rel| without its torsional part, −Mr on i, +Mr on j
// A wall is a surface of infinite radius and mass: R* = Ri, m* = mi, crj = 0.
#pragma once

#include <cmath>

#include "engine/geometry/vec.h"
#include "engine/physics/material.h"

namespace graindem {

// Compile-time selection of the contact-law terms a stage needs (Architecture: "skip what a
// scene doesn't need"). The general path is <true, true, *>; each specialisation must give the
// same numbers as the general path for scenes where the dropped term is zero (tested).
struct ContactTerms {
  bool friction = true;
  bool rolling = false;
  bool limit_force = false;
};

struct ContactGeometry {
  Vec3 normal;        // en, unit, from j to i
  double overlap;     // δn > 0
  double r_eff;       // R*
  double m_eff;       // m*
  double arm_i;       // cri = Ri − δn/2
  double arm_j;       // crj = Rj − δn/2 (0 for walls)
};

struct ContactKinematics {
  Vec3 relative_velocity;  // vi − vj of the centres (wall: vi − vwall)
  Vec3 omega_i;
  Vec3 omega_j;            // zero for walls
};

struct ContactForce {
  Vec3 force_i;   // on i; j receives −force_i
  Vec3 torque_i;
  Vec3 torque_j;
  double normal_force;    // Fn (signed; negative = attractive at the end of a damped contact)
  Vec3 tangential_force;  // Ft
};

inline constexpr double kSqrtFiveSixths = 0.91287092917527685576161630466800355658790782499663875;

template <bool kFriction, bool kRolling, bool kLimitForce>
inline ContactForce HertzMindlin(const ContactGeometry& g, const ContactKinematics& k,
                                 const PairCoefficients& c, double dt, bool update_shear,
                                 Vec3& shear) {
  ContactForce out;
  const Vec3& en = g.normal;
  const double vn = k.relative_velocity.dot(en);
  const double sqrtval = std::sqrt(g.r_eff * g.overlap);
  const double sn = 2.0 * c.y_eff * sqrtval;
  const double kn = 4.0 / 3.0 * c.y_eff * sqrtval;
  const double gamma_n = -2.0 * kSqrtFiveSixths * c.beta * std::sqrt(sn * g.m_eff);
  double fn = kn * g.overlap - gamma_n * vn;
  if constexpr (kLimitForce) {
    if (fn < 0.0) fn = 0.0;
  }
  out.normal_force = fn;
  out.force_i = fn * en;
  out.torque_i.setZero();
  out.torque_j.setZero();
  out.tangential_force.setZero();

  if constexpr (kFriction) {
    const Vec3 vt = k.relative_velocity - vn * en;
    const Vec3 wr = g.arm_i * k.omega_i + g.arm_j * k.omega_j;
    const Vec3 vtr = vt + en.cross(wr);
    if (update_shear) {  // false while forces are set up before a run (LIGGGHTS shearupdate)
      shear += vtr * dt;
      shear -= shear.dot(en) * en;
    }
    const double st = 8.0 * c.g_eff * sqrtval;
    const double kt = st;
    const double shear_mag = shear.norm();
    Vec3 ft = -kt * shear;
    const double ft_shear = kt * shear_mag;
    const double ft_friction = c.friction * std::abs(fn);
    if (ft_shear > ft_friction) {
      if (shear_mag != 0.0) {
        ft *= ft_friction / ft_shear;
        shear = -ft / kt;
      } else {
        ft.setZero();
      }
    } else {
      ft -= (gamma_n * c.sqrt_st_over_sn) * vtr;  // γt = −2√(5/6) β √(St m*)
    }
    out.tangential_force = ft;
    out.force_i += ft;
    const Vec3 tor = en.cross(ft);
    out.torque_i = -g.arm_i * tor;
    out.torque_j = -g.arm_j * tor;
  }

  if constexpr (kRolling) {
    const Vec3 w_roll = k.omega_i - k.omega_j;
    const double w_mag = w_roll.norm();
    if (w_mag > 0.0) {
      Vec3 t_roll = (c.rolling_friction * kn * g.overlap * g.r_eff / w_mag) * w_roll;
      t_roll -= t_roll.dot(en) * en;  // no torsional part
      out.torque_i -= t_roll;
      out.torque_j += t_roll;
    }
  }
  return out;
}

}  // namespace graindem
