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
  const Vec3& omega_i;     // references: the kernel reads them in place
  const Vec3& omega_j;     // zero for walls
};

struct ContactForce {
  Vec3 force_i;   // on i; j receives −force_i
  Vec3 torque_i;
  Vec3 torque_j;
  double normal_force;    // Fn (signed; negative = attractive at the end of a damped contact)
  Vec3 tangential_force;  // Ft
};

inline constexpr double kSqrtFiveSixths = 0.91287092917527685576161630466800355658790782499663875;

// Written on scalar components (not Eigen expressions): this is the innermost loop of every
// simulation, and component code lets the compiler keep everything in registers.
template <bool kFriction, bool kRolling, bool kLimitForce>
[[gnu::always_inline]] inline ContactForce HertzMindlin(const ContactGeometry& g,
                                                        const ContactKinematics& k,
                                                        const PairCoefficients& c, double dt,
                                                        bool update_shear, Vec3& shear) {
  ContactForce out;
  const double nx = g.normal.x(), ny = g.normal.y(), nz = g.normal.z();
  const double vrx = k.relative_velocity.x(), vry = k.relative_velocity.y(),
               vrz = k.relative_velocity.z();
  const double vn = vrx * nx + vry * ny + vrz * nz;
  const double sqrtval = std::sqrt(g.r_eff * g.overlap);
  const double sn = 2.0 * c.y_eff * sqrtval;
  const double kn = 4.0 / 3.0 * c.y_eff * sqrtval;
  const double gamma_n = -2.0 * kSqrtFiveSixths * c.beta * std::sqrt(sn * g.m_eff);
  double fn = kn * g.overlap - gamma_n * vn;
  if constexpr (kLimitForce) {
    if (fn < 0.0) fn = 0.0;
  }
  out.normal_force = fn;
  double fx = fn * nx, fy = fn * ny, fz = fn * nz;
  double tix = 0.0, tiy = 0.0, tiz = 0.0, tjx = 0.0, tjy = 0.0, tjz = 0.0;
  double ftx = 0.0, fty = 0.0, ftz = 0.0;

  if constexpr (kFriction) {
    // Relative tangential velocity of the contact points: vt + en × (cri ωi + crj ωj).
    const double wrx = g.arm_i * k.omega_i.x() + g.arm_j * k.omega_j.x();
    const double wry = g.arm_i * k.omega_i.y() + g.arm_j * k.omega_j.y();
    const double wrz = g.arm_i * k.omega_i.z() + g.arm_j * k.omega_j.z();
    const double vtrx = vrx - vn * nx + (ny * wrz - nz * wry);
    const double vtry = vry - vn * ny + (nz * wrx - nx * wrz);
    const double vtrz = vrz - vn * nz + (nx * wry - ny * wrx);
    double sx = shear.x(), sy = shear.y(), sz = shear.z();
    if (update_shear) {  // false while forces are set up before a run (LIGGGHTS shearupdate)
      sx += vtrx * dt;
      sy += vtry * dt;
      sz += vtrz * dt;
      const double rsht = sx * nx + sy * ny + sz * nz;
      sx -= rsht * nx;
      sy -= rsht * ny;
      sz -= rsht * nz;
    }
    const double kt = 8.0 * c.g_eff * sqrtval;  // kt = St
    const double shear_mag = std::sqrt(sx * sx + sy * sy + sz * sz);
    ftx = -kt * sx;
    fty = -kt * sy;
    ftz = -kt * sz;
    const double ft_shear = kt * shear_mag;
    const double ft_friction = c.friction * std::abs(fn);
    if (ft_shear > ft_friction) {
      if (shear_mag != 0.0) {
        const double ratio = ft_friction / ft_shear;
        ftx *= ratio;
        fty *= ratio;
        ftz *= ratio;
        sx = -ftx / kt;
        sy = -fty / kt;
        sz = -ftz / kt;
      } else {
        ftx = fty = ftz = 0.0;
      }
    } else {
      const double gamma_t = gamma_n * c.sqrt_st_over_sn;  // −2√(5/6) β √(St m*)
      ftx -= gamma_t * vtrx;
      fty -= gamma_t * vtry;
      ftz -= gamma_t * vtrz;
    }
    shear = Vec3(sx, sy, sz);
    fx += ftx;
    fy += fty;
    fz += ftz;
    const double torx = ny * ftz - nz * fty;  // en × Ft
    const double tory = nz * ftx - nx * ftz;
    const double torz = nx * fty - ny * ftx;
    tix = -g.arm_i * torx;
    tiy = -g.arm_i * tory;
    tiz = -g.arm_i * torz;
    tjx = -g.arm_j * torx;
    tjy = -g.arm_j * tory;
    tjz = -g.arm_j * torz;
  }

  if constexpr (kRolling) {
    const double wx = k.omega_i.x() - k.omega_j.x(), wy = k.omega_i.y() - k.omega_j.y(),
                 wz = k.omega_i.z() - k.omega_j.z();
    const double w_mag = std::sqrt(wx * wx + wy * wy + wz * wz);
    if (w_mag > 0.0) {
      const double scale = c.rolling_friction * kn * g.overlap * g.r_eff / w_mag;
      double rx = scale * wx, ry = scale * wy, rz = scale * wz;
      const double along = rx * nx + ry * ny + rz * nz;  // no torsional part
      rx -= along * nx;
      ry -= along * ny;
      rz -= along * nz;
      tix -= rx;
      tiy -= ry;
      tiz -= rz;
      tjx += rx;
      tjy += ry;
      tjz += rz;
    }
  }
  out.force_i = Vec3(fx, fy, fz);
  out.torque_i = Vec3(tix, tiy, tiz);
  out.torque_j = Vec3(tjx, tjy, tjz);
  out.tangential_force = Vec3(ftx, fty, ftz);
  return out;
}

}  // namespace graindem
