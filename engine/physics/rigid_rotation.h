// Free rotation of a rigid body by symmetric splitting of the kinetic energy
// T = L1²/2I1 + L2²/2I2 + L3²/2I3 into three exactly solvable rotations about the principal
// axes (Dullweber, Leimkuhler & McLachlan, J. Chem. Phys. 107, 5840 (1997); the scheme behind
// NO_SQUISH, Miller et al., J. Chem. Phys. 116, 8649 (2002)): R1(h/2) R2(h/2) R3(h) R2(h/2)
// R1(h/2). It is symplectic and time-reversible: |L| is conserved exactly (every sub-step is a
// rotation), the energy error stays bounded (no drift), and the quaternion stays unit up to
// round-off. Torques enter as half kicks of the world-frame angular momentum around it.
#pragma once

#include <cmath>

#include "engine/geometry/vec.h"

namespace graindem {

// One principal-axis sub-flow: the body turns about its axis `axis` by φ = h L_k / I_k, so its
// body-frame angular momentum turns by −φ about the same axis.
inline void RotateAboutPrincipalAxis(int axis, double h, const Vec3& inertia, Quat& q,
                                     Vec3& l_body) {
  const double phi = h * l_body[axis] / inertia[axis];
  const double c = std::cos(phi), s = std::sin(phi);
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  const double la = l_body[a], lb = l_body[b];
  l_body[a] = c * la + s * lb;  // R_axis(−φ) applied to (la, lb)
  l_body[b] = -s * la + c * lb;
  const double ch = std::cos(0.5 * phi), sh = std::sin(0.5 * phi);
  Quat turn(ch, 0.0, 0.0, 0.0);
  turn.vec()[axis] = sh;
  q = q * turn;
}

// Advances orientation `q` (body → world) over `dt` for a constant world angular momentum.
inline void FreeRotation(const Vec3& inertia, const Vec3& l_world, double dt, Quat& q) {
  Vec3 l_body = q.conjugate() * l_world;
  RotateAboutPrincipalAxis(0, 0.5 * dt, inertia, q, l_body);
  RotateAboutPrincipalAxis(1, 0.5 * dt, inertia, q, l_body);
  RotateAboutPrincipalAxis(2, dt, inertia, q, l_body);
  RotateAboutPrincipalAxis(1, 0.5 * dt, inertia, q, l_body);
  RotateAboutPrincipalAxis(0, 0.5 * dt, inertia, q, l_body);
  q.normalize();
}

// ω = R I⁻¹ Rᵀ L (world frame).
inline Vec3 WorldAngularVelocity(const Quat& q, const Vec3& inv_inertia, const Vec3& l_world) {
  return q * inv_inertia.cwiseProduct(q.conjugate() * l_world);
}

// L = R I Rᵀ ω (world frame).
inline Vec3 WorldAngularMomentum(const Quat& q, const Vec3& inertia, const Vec3& omega_world) {
  return q * inertia.cwiseProduct(q.conjugate() * omega_world);
}

}  // namespace graindem
