// What a World can hand out and take back: the records of its contacts (snapshots, analysis)
// and the state that continues a run bit for bit (checkpoint / restart).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"

namespace graindem {

// One contact, for snapshots and analysis. `j` is −1 − wall index for a wall contact.
struct ContactRecord {
  Index i = 0;  // member sphere
  Index j = 0;  // member sphere, or −1 − wall index
  Index body_i = 0;
  Index body_j = -1;          // −1 for walls
  Vec3 point;                 // contact point [m]
  Vec3 normal;                // unit, from j to i
  double overlap = 0.0;       // [m]
  double normal_force = 0.0;  // [N], signed
  Vec3 tangential_force;      // [N], on i
};

// Everything needed to continue a run bit for bit (checkpoint / restart): the dynamic state of
// bodies and walls, the forces of the last step, and the tangential history of every contact.
// The neighbour list is not part of it: results do not depend on when the list was built.
struct WorldState {
  // What the state is of: a digest of the bodies' make-up in their order (masses, inertia,
  // members, their radii and offsets; World::BodiesDigest). A world takes back only a state of
  // its own bodies, so a checkpoint written for another sample (say, by a build that numbers the
  // bodies of a specimen otherwise) is refused instead of continuing on the wrong grains.
  std::uint64_t bodies_digest = 0;
  double time = 0.0;
  std::int64_t step = 0;
  std::vector<Vec3> position, velocity, angular_velocity, force, torque;
  std::vector<Quat> orientation;
  std::vector<Vec3> angular_momentum;  // world frame; clump worlds only
  std::vector<Vec3> wall_point, wall_velocity;
  std::vector<Index> pair_i, pair_j;  // member spheres of contacts with history
  std::vector<Vec3> pair_shear;
  std::vector<Index> wall_sphere, wall_index;  // sphere–wall contacts with history
  std::vector<Vec3> wall_shear;
};

}  // namespace graindem
