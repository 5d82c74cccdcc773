// Rigid bodies and their member spheres, in structure-of-arrays form.
//
// Every particle is a rigid body with at least one member sphere; a plain sphere is a body with
// one member at its centre. Mass and principal moments of inertia are body properties (for a
// clump they come from its shape template, never from summing overlapping members).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/geometry/vec.h"

namespace graindem {

using Index = std::int32_t;

struct Bodies {
  std::vector<Vec3> position;          // centre of mass [m]
  std::vector<Vec3> velocity;          // [m/s]
  std::vector<Vec3> angular_velocity;  // world frame [rad/s]
  std::vector<Quat> orientation;       // body → world
  std::vector<Vec3> force;             // [N], accumulated each step
  std::vector<Vec3> torque;            // [N m]
  std::vector<double> mass;            // [kg]
  std::vector<double> volume;          // solid volume [m³] (clumps: from the shape template)
  std::vector<double> inv_mass;
  std::vector<Vec3> inertia;           // principal moments [kg m²]
  std::vector<Vec3> inv_inertia;
  std::vector<Index> first_member;     // members of body b: [first_member[b], first_member[b+1])

  Index size() const { return static_cast<Index>(position.size()); }
};

struct MemberSpheres {
  std::vector<Index> body;     // owning body
  std::vector<double> radius;  // [m]
  std::vector<Index> material;
  std::vector<Vec3> offset;    // position in the body frame [m] (zero for a plain sphere)

  Index size() const { return static_cast<Index>(body.size()); }
};

// Appends a solid sphere body (I = 2/5 m r²) with one member; returns its body index.
Index AddSphereBody(Bodies& bodies, MemberSpheres& members, const Vec3& position,
                    const Vec3& velocity, const Vec3& angular_velocity, double radius,
                    double density, Index material);

// Appends a rigid clump: members given in its principal body frame (origin at the centre of
// mass), mass and principal moments from its shape template; returns its body index.
Index AddClumpBody(Bodies& bodies, MemberSpheres& members, const Vec3& position,
                   const Vec3& velocity, const Vec3& angular_velocity, const Quat& orientation,
                   double mass, double volume, const Vec3& principal_inertia,
                   const std::vector<Vec3>& offsets, const std::vector<double>& radii,
                   Index material);

}  // namespace graindem
