// The two halves of one velocity-Verlet step (the splitting of LIGGGHTS `fix nve/sphere`), for
// plain spheres and for rigid clumps:
//   InitialIntegrate: v += F/m dt/2, ω += T/I dt/2 (clumps: L += T dt/2, free rotation), x += v dt
//   FinalIntegrate:   v += F/m dt/2, ω += T/I dt/2 (clumps: L += T dt/2, ω from L)
// Plain spheres have isotropic inertia, so ω is kicked directly; clumps carry the world-frame
// angular momentum L and turn by the symmetric splitting of rigid_rotation.h.
#pragma once

#include <vector>

#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"

namespace graindem {

// Spheres: first half kick and drift. Returns the largest squared displacement of any sphere
// from `reference` (its position at the last neighbour build).
double InitialIntegrateSpheres(Bodies& bodies, double dt, const Vec3* reference);
// Clumps: first half kick, drift and free rotation; ω follows from L.
void InitialIntegrateClumps(Bodies& bodies, std::vector<Vec3>& angular_momentum, double dt);

// Second half kick. Returns true when some body's speed is not ≤ `speed_limit2`^½ (NaN included)
// or its angular velocity is not finite: the caller reports which (stability_guards.h).
bool FinalIntegrateSpheres(Bodies& bodies, double dt, double speed_limit2);
bool FinalIntegrateClumps(Bodies& bodies, std::vector<Vec3>& angular_momentum, double dt,
                          double speed_limit2);

}  // namespace graindem
