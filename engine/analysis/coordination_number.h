// Coordination numbers of a packing.
//
//   Z   = 2 C / N: C distinct pairs of touching bodies (a clump pair touching through several
//         member spheres counts once), N bodies. Wall contacts are not counted.
//   Z_m = (2 C − N1) / (N − N0 − N1), the "mechanical" coordination number (Thornton 2000):
//         rattlers — bodies with no contact (N0) or a single one (N1) that carry no load — are
//         removed. Frictionless packings at jamming have Z_m → 6 (isostatic), frictional ones
//         Z_m ≥ 4, a check on a specimen's state.
#pragma once

#include <vector>

#include "engine/physics/world.h"

namespace graindem {

struct CoordinationNumber {
  double z = 0.0;
  double z_mechanical = 0.0;
  std::int64_t contacts = 0;  // distinct touching body pairs
  std::int64_t rattlers = 0;  // N0 + N1
};

CoordinationNumber ComputeCoordinationNumber(Index bodies,
                                             const std::vector<ContactRecord>& particle_contacts);

}  // namespace graindem
