// The force kernels: every pair and wall contact of the member spheres in one pass, with the
// Hertz–Mindlin law of hertz_mindlin.h compiled for the terms a stage needs (ContactTerms) and,
// for plain-sphere worlds, the weight. The table of specialisations is generated from
// ContactTerms × gravity (contact_kernels.cc); each must give the numbers of the general kernel
// wherever the terms it drops are zero (tests/engine/test_world.cc, Kernels.*).
//
// Order of summation, fixed so results are bitwise independent of the thread count:
//   1. per sphere i, in blocks of kContactBlock: its row of listed pairs (i < j) and its
//      candidate walls; the i side is summed at once, the j side (force on i, torque on j) goes
//      to a per-pair buffer; each wall's force is summed per block;
//   2. per sphere s: the j side of every pair in which s is second, in pair order; its weight.
//      Clump worlds (the indexed kernels) do this per body, and sum the body's members on it
//      right after (ContactKernelArgs::body_force).
// Where the CPU has AVX2 the selected kernel evaluates the pair law in SIMD lanes
// (contact_batch.h) inside step 1 and keeps this order, so the numbers are the same bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/geometry/vec.h"
#include "engine/physics/bodies.h"
#include "engine/physics/hertz_mindlin.h"
#include "engine/physics/material.h"
#include "engine/physics/neighbor_list.h"
#include "engine/physics/wall_contacts.h"
#include "engine/physics/walls.h"

namespace graindem {

// Spheres per block of the first pass (see the order of summation above).
inline constexpr Index kContactBlock = 256;

// One thread's batch of touching pairs for the batched law (contact_batch.h): the fields, the
// listed pair of each contact and, per sphere of the block, where its contacts start.
struct ContactBatchScratch {
  std::vector<double> storage;
  std::vector<Index> pair;
  std::vector<Index> start;
  Index stride = 0;
  // Room for `contacts` contacts of `spheres` spheres; returns the fields, 32-byte aligned.
  double* Reserve(Index contacts, Index spheres);
};

// Per listed pair: the j side of its force (force on i, torque on j), valid where touching.
struct PairContacts {
  std::vector<Vec3> force;
  std::vector<Vec3> torque_j;
  std::vector<std::uint8_t> touching;
  std::vector<ContactBatchScratch> batch;  // one per thread
  // After a neighbour rebuild every slot may hold history or force from before: the next force
  // computation clears those that are not in contact.
  void Resize(Index pairs);
};

// What one force computation reads and writes. Per member sphere: a plain sphere is its body;
// a clump member has the kinematics of its place on the body (clump_members.h).
struct ContactKernelArgs {
  Index spheres = 0;
  const Vec3* position = nullptr;
  const Vec3* velocity = nullptr;
  const Vec3* angular_velocity = nullptr;
  // Clump worlds: velocity and angular_velocity are per body, and sphere s moves with body
  // b = member_body[s] at velocity[b] + angular_velocity[b] × arm[s] (arm: the member centre's
  // world-frame offset from the body centre), formed only for the contacts that touch. Null:
  // velocity and angular_velocity are per sphere.
  const Index* member_body = nullptr;
  const Vec3* arm = nullptr;
  const double* mass = nullptr;           // the mass a contact on the sphere moves [kg]
  const double* radius = nullptr;         // [m]
  const double* overlap_limit = nullptr;  // overlap at which a contact is not resolved [m]
  const Index* material = nullptr;
  Index one_material = -1;  // the material of every sphere, or −1 when they differ
  const MaterialTable* materials = nullptr;
  const std::vector<Wall>* walls = nullptr;
  NeighborList* neighbors = nullptr;  // pairs and their tangential history
  PairContacts* pairs = nullptr;
  WallContacts* wall_contacts = nullptr;
  // The spheres the pass visits, ascending, and where each block of kContactBlock spheres starts
  // among them: active[block_active_start[blk] .. block_active_start[blk + 1]). Every sphere
  // with a listed pair or a candidate wall must be among them; the others' force and torque are
  // not written. Null: every sphere (kernels selected with `indexed` false ignore them).
  const Index* active = nullptr;
  Index active_count = 0;
  const Index* block_active_start = nullptr;
  Vec3* force = nullptr;        // out, per sphere [N]
  Vec3* torque = nullptr;       // out, per sphere [N m]
  // Indexed kernels (clump worlds): the bodies the active members belong to, in member order.
  // The second pass sums each body's member forces and torques on it (Σ f, Σ (x − X) × f + t,
  // member by member in ascending order, then the weight mass × gravity), so no separate pass
  // over the members does it. Body b's active members are
  // active[body_active_start[b] .. body_active_start[b + 1]).
  Index bodies = 0;
  const Index* body_active_start = nullptr;
  const Vec3* body_position = nullptr;
  const double* body_mass = nullptr;
  Vec3* body_force = nullptr;   // out, per body [N]
  Vec3* body_torque = nullptr;  // out, per body [N m]
  // Indexed kernels: per sphere, written for the active ones, 1 where some contact of the sphere
  // touched this step (a pair on either side or a wall), else 0. The body sums leave out the
  // members with 0: their force and torque are +0, and a sum that starts at +0 is never −0, so
  // adding ±0 to it changes no bit (the ~85 % of active members that touch nothing).
  std::uint8_t* touched = nullptr;
  Vec3 gravity = Vec3::Zero();  // added per sphere by kernels compiled with gravity
  double dt = 0.0;
  // False for the set-up computation at the start of a run (LIGGGHTS shearupdate).
  bool update_shear = true;
};

// Returns true when some contact overlapped by at least the smaller overlap limit of its two
// spheres (a wall: the sphere's): the Hertz contact is then no longer resolved.
using ContactKernel = bool (*)(const ContactKernelArgs&);

// The specialisation for these terms; `gravity` adds the weight in the kernel (plain-sphere
// worlds; clump worlds add it per body when member forces are summed); `members` reads the
// velocities of clump members from their bodies (ContactKernelArgs::arm); `indexed` also visits
// only ContactKernelArgs::active and sums the members on their bodies. The member kernels are
// compiled without gravity only: a clump world never asks for it.
ContactKernel SelectContactKernel(ContactTerms terms, bool gravity, bool indexed = false,
                                  bool members = false);
// How run files and summaries name it: "spheres" or "clumps", then each term it computes, e.g.
// "spheres+friction+gravity".
std::string ContactKernelName(bool clumps, ContactTerms terms, bool gravity);

}  // namespace graindem
