#include "engine/physics/contact_kernels.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include "engine/physics/contact_batch.h"
#include "engine/physics/parallel.h"

namespace graindem {

void PairContacts::Resize(Index pairs) {
  const size_t p = static_cast<size_t>(pairs);
  force.resize(p);
  torque_j.resize(p);
  touching.assign(p, 1);
}

double* ContactBatchScratch::Reserve(Index contacts, Index spheres) {
  const Index lanes = kBatchLanes;
  const Index needed = (contacts + lanes - 1) / lanes * lanes;
  if (needed > stride) stride = needed + needed / 4 + lanes - (needed + needed / 4) % lanes;
  const size_t doubles = static_cast<size_t>(stride) * kBatchFields + 4;
  if (storage.size() < doubles) storage.resize(doubles);
  if (pair.size() < static_cast<size_t>(stride)) pair.resize(static_cast<size_t>(stride));
  if (start.size() < static_cast<size_t>(spheres) + 1) start.resize(static_cast<size_t>(spheres) + 1);
  // Align the first field to 32 bytes (every field then is: stride is a multiple of 4).
  const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
  return storage.data() + ((32 - address % 32) % 32) / sizeof(double);
}

// The batched law reads a PairCoefficients as six doubles in field order.
static_assert(offsetof(PairCoefficients, g_eff) == 1 * sizeof(double) &&
              offsetof(PairCoefficients, beta) == 2 * sizeof(double) &&
              offsetof(PairCoefficients, sqrt_st_over_sn) == 3 * sizeof(double) &&
              offsetof(PairCoefficients, friction) == 4 * sizeof(double) &&
              offsetof(PairCoefficients, rolling_friction) == 5 * sizeof(double) &&
              kBatchMuR - kBatchYEff == 5);

namespace {

// The first pass's blocks and the indexed second pass's bodies are cut into one contiguous run
// per thread of about equal work (ThreadShare, parallel.h). Contacts are spread unevenly through
// a world (a specimen settling under gravity is dense at the bottom and loose at the top, and
// clump worlds visit only their active members): a static split of the blocks in halves left one
// of two threads waiting for the other for ~25 % of a clump campaign's samples. Blocks taken as
// threads came free balanced it but moved each block's data between the cores' caches from step
// to step (−30 % on two threads for the settled sphere bed); runs cut by work keep both. Which
// thread computes a block changes no bit: every output of a block (its spheres' force and
// torque, its pairs' buffers and history, its row of wall sums) is its own.

// This thread's blocks of the first pass (ThreadShare): weighted by the spheres visited plus
// their listed pairs.
template <bool kIndexed>
std::pair<Index, Index> ThreadBlocks(const ContactKernelArgs& a, const Index* row_start, Index n,
                                     Index n_blocks) {
  return ThreadShare(n_blocks, [&](Index blk) -> std::int64_t {
    if constexpr (kIndexed) {
      const Index q0 = a.block_active_start[blk], q1 = a.block_active_start[blk + 1];
      if (q0 == q1) return 0;
      return (q1 - q0) + (row_start[a.active[q1 - 1] + 1] - row_start[a.active[q0]]);
    } else {
      const Index i0 = blk * kContactBlock, i1 = std::min(n, i0 + kContactBlock);
      return (i1 - i0) + (row_start[i1] - row_start[i0]);
    }
  });
}

// The velocity and angular velocity of sphere i: its own (kMembers false), or for a clump
// member its body's V + ω × arm with the operations of ClumpMembers::Place's former per-member
// velocity, so the numbers are bitwise those of a velocity stored per member.
template <bool kMembers>
struct SphereMotion {
  const Vec3* v;
  const Vec3* w;
  const Index* body;
  const Vec3* arm;
  explicit SphereMotion(const ContactKernelArgs& a)
      : v(a.velocity), w(a.angular_velocity), body(a.member_body), arm(a.arm) {}
  Vec3 velocity(Index i) const {
    if constexpr (!kMembers) {
      return v[i];
    } else {
      const Index b = body[i];
      const Vec3& vb = v[b];
      const double wx = w[b].x(), wy = w[b].y(), wz = w[b].z();
      const double ax = arm[i].x(), ay = arm[i].y(), az = arm[i].z();
      return Vec3(vb.x() + (wy * az - wz * ay), vb.y() + (wz * ax - wx * az),
                  vb.z() + (wx * ay - wy * ax));
    }
  }
  const Vec3& angular_velocity(Index i) const {
    if constexpr (!kMembers) {
      return w[i];
    } else {
      return w[body[i]];
    }
  }
};

// 2. The j side of every pair, gathered per sphere in pair order; gravity. Called inside a
//    kernel's parallel region (an orphaned worksharing loop). Indexed (clump worlds): per body.
//    A body's active members' columns are one run of the column list (idle members have none),
//    walked in one loop that subtracts each pair from its second sphere — per sphere the same
//    terms in the same order as a loop per sphere, without a loop exit per sphere to mispredict.
//    Then the members are summed on the body in ascending order, the sums of
//    ClumpMembers::ReduceForces bit for bit, without a pass of their own.
template <bool kGravity, bool kIndexed>
void GatherSecondSides(const ContactKernelArgs& a) {
  const NeighborList& neighbors = *a.neighbors;
  const Index* col_start = neighbors.col_start().data();
  const Index* col_pair = neighbors.col_pair().data();
  const std::uint8_t* touching = a.pairs->touching.data();
  const Vec3* pair_force = a.pairs->force.data();
  const Vec3* pair_torque_j = a.pairs->torque_j.data();
  Vec3* force = a.force;
  Vec3* torque = a.torque;
  if constexpr (!kIndexed) {
#pragma omp for schedule(static)
    for (Index s = 0; s < a.spheres; ++s) {
      Vec3 f = force[s], t = torque[s];
      for (Index c = col_start[s]; c < col_start[s + 1]; ++c) {
        const Index k = col_pair[c];
        if (!touching[k]) continue;
        f -= pair_force[k];
        t += pair_torque_j[k];
      }
      if constexpr (kGravity) f += a.mass[s] * a.gravity;
      force[s] = f;
      torque[s] = t;
    }
  } else {
    const Index* partner = neighbors.partner().data();
    const Index* active = a.active;
    const Index* body_start = a.body_active_start;
    const Vec3* x = a.position;
    const bool weight = a.gravity.squaredNorm() > 0.0;
    std::uint8_t* touched = a.touched;
    // This thread's bodies, weighted by their active members and these members' columns.
    const auto [b_first, b_last] = ThreadShare(a.bodies, [&](Index b) -> std::int64_t {
      const Index q0 = body_start[b], q1 = body_start[b + 1];
      if (q0 == q1) return 1;
      return 1 + (q1 - q0) + (col_start[active[q1 - 1] + 1] - col_start[active[q0]]);
    });
    for (Index b = b_first; b < b_last; ++b) {
      const Index q_begin = body_start[b], q_end = body_start[b + 1];
      Vec3 f = Vec3::Zero(), t = Vec3::Zero();
      if (q_begin < q_end) {
        const Index c_end = col_start[active[q_end - 1] + 1];
        for (Index c = col_start[active[q_begin]]; c < c_end; ++c) {
          const Index k = col_pair[c];
          if (!touching[k]) continue;
          const Index s = partner[k];
          force[s] -= pair_force[k];
          torque[s] += pair_torque_j[k];
          touched[s] = 1;
        }
        // Only the members a contact touched: the others' force and torque are +0 (set so by
        // the first pass, nothing added since), and their terms (±0: the arm × +0 may be −0)
        // change no bit of f and t, which start at +0 and so are never −0 (round to nearest:
        // x + (−x) = +0, +0 + −0 = +0). They are picked without a branch, in chunks, in
        // ascending order.
        const Vec3 xb = a.body_position[b];
        constexpr Index kChunk = 64;
        Index picked[kChunk];
        for (Index q0 = q_begin; q0 < q_end; q0 += kChunk) {
          const Index q1 = std::min(q_end, q0 + kChunk);
          Index count = 0;
          for (Index q = q0; q < q1; ++q) {
            const Index s = active[q];
            picked[count] = s;
            count += touched[s];
          }
          for (Index e = 0; e < count; ++e) {
            const Index s = picked[e];
            f += force[s];
            t += (x[s] - xb).cross(force[s]) + torque[s];
          }
        }
      }
      if (weight) f += a.body_mass[b] * a.gravity;
      a.body_force[b] = f;
      a.body_torque[b] = t;
    }
  }
}

// kIndexed: visit only a.active's spheres (clump worlds), in the same blocks and order.
// kMembers: clump members (velocities from their bodies, ContactKernelArgs::arm); kIndexed
// implies it.
template <ContactTerms kTerms, bool kGravity, bool kIndexed, bool kMembers>
bool ComputeContactForces(const ContactKernelArgs& a) {
  constexpr bool kFriction = kTerms.friction, kRolling = kTerms.rolling,
                 kLimitForce = kTerms.limit_force;
  const double dt = a.dt;
  const bool update_shear = a.update_shear;
  const Index n = a.spheres;
  NeighborList& neighbors = *a.neighbors;
  const Index n_pairs = neighbors.pair_count();
  const Vec3* x = a.position;
  const SphereMotion<kMembers> motion(a);
  const double* m = a.mass;
  const double* rad = a.radius;
  const double* limit = a.overlap_limit;
  const Index* mat = a.material;
  const MaterialTable& materials = *a.materials;
  const std::vector<Wall>& walls = *a.walls;
  const Index* row_start = neighbors.row_start().data();
  const Index* partner = neighbors.partner().data();
  Vec3* shear = neighbors.shear().data();
  std::uint8_t* touching = a.pairs->touching.data();
  Vec3* pair_force = a.pairs->force.data();
  Vec3* pair_torque_j = a.pairs->torque_j.data();
  WallContacts& wc = *a.wall_contacts;
  const Index* cand_start = wc.candidate_start();
  const Index* cand = wc.candidates();
  Vec3* wall_shear = wc.shear();
  Vec3* wall_contact_force = wc.contact_force();
  std::uint8_t* wall_touching = wc.touching();
  Vec3* force = a.force;
  Vec3* torque = a.torque;
  const Vec3 zero = Vec3::Zero();
  const Index nw = wc.walls();
  const Index n_blocks = (n + kContactBlock - 1) / kContactBlock;
  Vec3* block_wall_force = wc.ClearBlockForces(n_blocks);
  const Index* active = a.active;
  const Index* active_start = a.block_active_start;
  int any_deep = 0;

#pragma omp parallel if (n_pairs + n > kParallelThreshold)
  {
    // 1. Per sphere i, in fixed blocks: its row of pairs (i < j) and its walls. The i side of
    //    each pair is summed at once; the j side goes to the buffer (force on i, torque on j).
    const auto [blk_first, blk_last] = ThreadBlocks<kIndexed>(a, row_start, n, n_blocks);
    int deep = 0;
    for (Index blk = blk_first; blk < blk_last; ++blk) {
      const Index q_begin = kIndexed ? active_start[blk] : blk * kContactBlock;
      const Index q_end = kIndexed ? active_start[blk + 1] : std::min(n, (blk + 1) * kContactBlock);
      for (Index q = q_begin; q < q_end; ++q) {
        const Index i = kIndexed ? active[q] : q;
        Vec3 f = zero, t = zero;
        std::uint8_t hit = 0;  // some contact of i touches (indexed: ContactKernelArgs::touched)
        const Vec3 xi = x[i];
        const double ri = rad[i];
        const double limit_i = limit[i];
        for (Index k = row_start[i]; k < row_start[i + 1]; ++k) {
          const Index j = partner[k];
          const Vec3 delta = xi - x[j];
          const double rsq = delta.squaredNorm();
          const double radsum = ri + rad[j];
          if (rsq >= radsum * radsum) {
            // Separated: clear the history once (most listed pairs stay apart for many steps;
            // the flag saves rewriting their buffers every step).
            if (touching[k]) {
              pair_force[k].setZero();
              pair_torque_j[k].setZero();
              if constexpr (kFriction) shear[k].setZero();
              touching[k] = 0;
            }
            continue;
          }
          const double r = std::sqrt(rsq);
          const double overlap = radsum - r;
          if (overlap >= std::min(limit_i, limit[j])) deep = 1;
          ContactGeometry g;
          g.normal = delta / r;
          g.overlap = overlap;
          g.r_eff = ri * rad[j] / radsum;
          g.m_eff = m[i] * m[j] / (m[i] + m[j]);
          g.arm_i = ri - 0.5 * overlap;
          g.arm_j = rad[j] - 0.5 * overlap;
          const ContactKinematics kin{motion.velocity(i) - motion.velocity(j),
                                     motion.angular_velocity(i), motion.angular_velocity(j)};
          const ContactForce cf = HertzMindlin<kFriction, kRolling, kLimitForce>(
              g, kin, materials.pair(mat[i], mat[j]), dt, update_shear, shear[k]);
          f += cf.force_i;
          t += cf.torque_i;
          pair_force[k] = cf.force_i;
          pair_torque_j[k] = cf.torque_j;
          touching[k] = 1;
          hit = 1;
        }
        for (Index c = cand_start[i]; c < cand_start[i + 1]; ++c) {
          const Index wi = cand[c];
          const Wall& wall = walls[static_cast<size_t>(wi)];
          const size_t slot = wc.slot(i, wi);
          const auto touch = TouchWall(wall, xi, ri);
          if (!touch) {
            if (wall_touching[slot]) {
              if constexpr (kFriction) wall_shear[slot].setZero();
              wall_contact_force[slot].setZero();
              wall_touching[slot] = 0;
            }
            continue;
          }
          wall_touching[slot] = 1;
          hit = 1;
          ContactGeometry g;
          g.normal = touch->normal;
          g.overlap = ri - touch->distance;
          if (g.overlap >= limit_i) deep = 1;
          g.r_eff = ri;
          g.m_eff = m[i];
          g.arm_i = ri - 0.5 * g.overlap;
          g.arm_j = 0.0;
          const ContactKinematics kin{motion.velocity(i) - wall.velocity,
                                     motion.angular_velocity(i), zero};
          const ContactForce cf = HertzMindlin<kFriction, kRolling, kLimitForce>(
              g, kin, materials.pair(mat[i], wall.material), dt, update_shear, wall_shear[slot]);
          wall_contact_force[slot] = cf.force_i;
          block_wall_force[static_cast<size_t>(blk * nw + wi)] -= cf.force_i;
          f += cf.force_i;
          t += cf.torque_i;
        }
        force[i] = f;
        torque[i] = t;
        if constexpr (kIndexed) a.touched[i] = hit;
      }
    }

    if (deep != 0) {
#pragma omp atomic write
      any_deep = 1;
    }
#pragma omp barrier

    // 2. The j side of every pair; gravity; clump members summed on their bodies.
    GatherSecondSides<kGravity, kIndexed>(a);
  }
  wc.FinishWallForces(n_blocks);
  return any_deep != 0;
}

// Spheres per batch of the batched pass: ~2–5 touching pairs each × 40 fields × 8 bytes, so a
// batch of 32 spheres (≈ 25–50 kB) stays in the first- and second-level caches.
constexpr Index kBatchSpheres = 32;

// The same pass with the pair law batched in SIMD lanes (contact_batch.h): bitwise the same
// numbers as ComputeContactForces, which stays the scalar reference (and is kept apart, not
// merged with this one, so its first pass is the plain loop per sphere it always was).
template <ContactTerms kTerms, bool kGravity, bool kIndexed, bool kMembers>
bool ComputeContactForcesBatched(const ContactKernelArgs& a) {
  const ContactBatchLaw batch_law = SelectContactBatchLaw(kTerms.friction, kTerms.rolling,
                                                          kTerms.limit_force);
  if (batch_law == nullptr) {
    return ComputeContactForces<kTerms, kGravity, kIndexed, kMembers>(a);  // forced scalar
  }
  constexpr bool kFriction = kTerms.friction, kRolling = kTerms.rolling,
                 kLimitForce = kTerms.limit_force;
  const double dt = a.dt;
  const bool update_shear = a.update_shear;
  const Index n = a.spheres;
  NeighborList& neighbors = *a.neighbors;
  const Index n_pairs = neighbors.pair_count();
  const Vec3* x = a.position;
  const SphereMotion<kMembers> motion(a);
  const Vec3* v = a.velocity;
  const Vec3* w = a.angular_velocity;
  const double* m = a.mass;
  const double* rad = a.radius;
  const double* limit = a.overlap_limit;
  const Index* mat = a.material;
  const MaterialTable& materials = *a.materials;
  const std::vector<Wall>& walls = *a.walls;
  const Index* row_start = neighbors.row_start().data();
  const Index* partner = neighbors.partner().data();
  const Index* first = neighbors.first().data();  // first sphere of each pair
  Vec3* shear = neighbors.shear().data();
  std::uint8_t* touching = a.pairs->touching.data();
  Vec3* pair_force = a.pairs->force.data();
  Vec3* pair_torque_j = a.pairs->torque_j.data();
  WallContacts& wc = *a.wall_contacts;
  const Index* cand_start = wc.candidate_start();
  const Index* cand = wc.candidates();
  Vec3* wall_shear = wc.shear();
  Vec3* wall_contact_force = wc.contact_force();
  std::uint8_t* wall_touching = wc.touching();
  Vec3* force = a.force;
  Vec3* torque = a.torque;
  const Vec3 zero = Vec3::Zero();
  const Index nw = wc.walls();
  const Index n_blocks = (n + kContactBlock - 1) / kContactBlock;
  Vec3* block_wall_force = wc.ClearBlockForces(n_blocks);
  const Index* active = a.active;
  const Index* active_start = a.block_active_start;
  int any_deep = 0;
  // One material for every sphere: the six coefficients are not gathered per contact.
  const double* uniform =
      a.one_material >= 0 ? &materials.pair(a.one_material, a.one_material).y_eff : nullptr;
  const int gathered = uniform != nullptr ? kBatchYEff : kBatchSx + 3;
  a.pairs->batch.resize(static_cast<size_t>(omp_get_max_threads()));
  std::uint8_t* touched = a.touched;  // indexed only (ContactKernelArgs::touched)

  // A listed pair whose spheres are apart: clear its history once (most listed pairs stay apart
  // for many steps; the flag saves rewriting their buffers every step).
  auto separate = [&](Index k) __attribute__((always_inline)) {
    if (touching[k]) {
      pair_force[k].setZero();
      pair_torque_j[k].setZero();
      if constexpr (kFriction) shear[k].setZero();
      touching[k] = 0;
    }
  };
  // Sphere i's candidate walls, summed after its pairs. (`deep` is passed in: inside the
  // parallel loop it is each thread's reduction copy.)
  auto wall_law = [&](Index i, Index blk, Vec3& f, Vec3& t, int& deep_out)
                      __attribute__((always_inline)) {
    if (kIndexed && cand_start[i] == cand_start[i + 1]) return;  // most clump members
    const Vec3& xi = x[i];
    const double ri = rad[i];
    for (Index c = cand_start[i]; c < cand_start[i + 1]; ++c) {
      const Index wi = cand[c];
      const Wall& wall = walls[static_cast<size_t>(wi)];
      const size_t slot = wc.slot(i, wi);
      const auto touch = TouchWall(wall, xi, ri);
      if (!touch) {
        if (wall_touching[slot]) {
          if constexpr (kFriction) wall_shear[slot].setZero();
          wall_contact_force[slot].setZero();
          wall_touching[slot] = 0;
        }
        continue;
      }
      wall_touching[slot] = 1;
      if constexpr (kIndexed) touched[i] = 1;
      ContactGeometry g;
      g.normal = touch->normal;
      g.overlap = ri - touch->distance;
      if (g.overlap >= limit[i]) deep_out = 1;
      g.r_eff = ri;
      g.m_eff = m[i];
      g.arm_i = ri - 0.5 * g.overlap;
      g.arm_j = 0.0;
      const ContactKinematics kin{motion.velocity(i) - wall.velocity,
                                 motion.angular_velocity(i), zero};
      const ContactForce cf = HertzMindlin<kFriction, kRolling, kLimitForce>(
          g, kin, materials.pair(mat[i], wall.material), dt, update_shear, wall_shear[slot]);
      wall_contact_force[slot] = cf.force_i;
      block_wall_force[static_cast<size_t>(blk * nw + wi)] -= cf.force_i;
      f += cf.force_i;
      t += cf.torque_i;
    }
  };

#pragma omp parallel if (n_pairs + n > kParallelThreshold)
  {
    // 1. Per sphere i, in fixed blocks: its row of pairs (i < j) and its walls. The i side of
    //    each pair is summed at once; the j side goes to the buffer (force on i, torque on j).
    const auto [blk_first, blk_last] = ThreadBlocks<kIndexed>(a, row_start, n, n_blocks);
    int deep = 0;
    for (Index blk = blk_first; blk < blk_last; ++blk) {
      const Index blk_begin = kIndexed ? active_start[blk] : blk * kContactBlock;
      const Index blk_end =
          kIndexed ? active_start[blk + 1] : std::min(n, (blk + 1) * kContactBlock);
      // In chunks of kBatchSpheres spheres, so the batch stays in the first-level cache. Clump
      // members touch ~0.1–0.2 contacts each, so a whole block is one batch (of ~20–50).
      const Index chunk = kIndexed ? kContactBlock : kBatchSpheres;
      for (Index s_begin = blk_begin; s_begin < blk_end; s_begin += chunk) {
        const Index s_end = std::min(blk_end, s_begin + chunk);
        // Spheres [s_begin, s_end) (entries of `active` when indexed): gather their touching
        // pairs field by field, evaluate the law for all of them, then sum per sphere in pair
        // order as the scalar kernel does.
        const Index i_first = kIndexed ? active[s_begin] : s_begin;
        const Index i_last = kIndexed ? active[s_end - 1] : s_end - 1;
        ContactBatchScratch& b = a.pairs->batch[static_cast<size_t>(omp_get_thread_num())];
        double* const fields =
            b.Reserve(row_start[i_last + 1] - row_start[i_first], s_end - s_begin);
        const Index stride = b.stride;
        double* F[kBatchFields];
        for (int f = 0; f < kBatchFields; ++f) F[f] = fields + static_cast<std::ptrdiff_t>(f) * stride;
        Index* const batch_pair = b.pair.data();
        Index* const batch_start = b.start.data();  // per sphere i: batch_start[i - s_begin]
        Index count = 0;
        // Touching pair k of spheres i < j: its fields into lane `count` (the i side's radius,
        // mass, limit, vi − vj and ωi as the caller has them).
        auto gather = [&](Index i, Index j, Index k, const Vec3& delta, double rsq, double ri,
                          double mi, double limit_i, const Vec3& vr, const Vec3& wi,
                          const Vec3& wj) __attribute__((always_inline)) {
          const Vec3& sk = shear[k];
          F[kBatchDx][count] = delta.x();
          F[kBatchDy][count] = delta.y();
          F[kBatchDz][count] = delta.z();
          F[kBatchRsq][count] = rsq;
          F[kBatchRadI][count] = ri;
          F[kBatchRadJ][count] = rad[j];
          F[kBatchMassI][count] = mi;
          F[kBatchMassJ][count] = m[j];
          F[kBatchVx][count] = vr.x();
          F[kBatchVy][count] = vr.y();
          F[kBatchVz][count] = vr.z();
          F[kBatchWix][count] = wi.x();
          F[kBatchWiy][count] = wi.y();
          F[kBatchWiz][count] = wi.z();
          F[kBatchWjx][count] = wj.x();
          F[kBatchWjy][count] = wj.y();
          F[kBatchWjz][count] = wj.z();
          if (uniform == nullptr) {
            const PairCoefficients& pc = materials.pair(mat[i], mat[j]);
            F[kBatchYEff][count] = pc.y_eff;
            F[kBatchGEff][count] = pc.g_eff;
            F[kBatchBeta][count] = pc.beta;
            F[kBatchStSn][count] = pc.sqrt_st_over_sn;
            F[kBatchMu][count] = pc.friction;
            F[kBatchMuR][count] = pc.rolling_friction;
          }
          F[kBatchLimit][count] = std::min(limit_i, limit[j]);
          F[kBatchSx][count] = sk.x();
          F[kBatchSy][count] = sk.y();
          F[kBatchSz][count] = sk.z();
          batch_pair[count] = k;
          ++count;
        };
        // Clump members: most listed pairs do not touch, so the i side's kinematics are read
        // (and its velocity formed) only for those that do.
        auto gather_member = [&](Index i, Index j, Index k, const Vec3& delta, double rsq)
                                 __attribute__((always_inline)) {
          gather(i, j, k, delta, rsq, rad[i], m[i], limit[i],
                 motion.velocity(i) - motion.velocity(j), motion.angular_velocity(i),
                 motion.angular_velocity(j));
        };
        if constexpr (kIndexed) {
          // Clump members: the chunk's pairs are one run of the list (idle members have none),
          // walked in one loop with the first sphere of each pair from the list — no loop exit
          // per member to mispredict (members have 0–3 listed pairs, most not touching).
          const Index* owner = first;
          for (Index k = row_start[i_first]; k < row_start[i_last + 1]; ++k) {
            const Index i = owner[k], j = partner[k];
            const Vec3 delta = x[i] - x[j];
            const double rsq = delta.squaredNorm();
            const double radsum = rad[i] + rad[j];
            if (rsq >= radsum * radsum) {
              separate(k);
              continue;
            }
            gather_member(i, j, k, delta, rsq);
          }
        } else {
          for (Index i = s_begin; i < s_end; ++i) {
            batch_start[i - s_begin] = count;
            const Vec3 xi = x[i];
            const double ri = rad[i];
            // Plain spheres: the i side's kinematics once per sphere.
            const Vec3 vi = kMembers ? zero : v[i], wi = kMembers ? zero : w[i];
            const double mi = kMembers ? 0.0 : m[i], limit_i = kMembers ? 0.0 : limit[i];
            for (Index k = row_start[i]; k < row_start[i + 1]; ++k) {
              const Index j = partner[k];
              const Vec3 delta = xi - x[j];
              const double rsq = delta.squaredNorm();
              const double radsum = ri + rad[j];
              if (rsq >= radsum * radsum) {
                separate(k);
                continue;
              }
              if constexpr (kMembers) {
                gather_member(i, j, k, delta, rsq);
              } else {
                gather(i, j, k, delta, rsq, ri, mi, limit_i, vi - v[j], wi, w[j]);
              }
            }
          }
          batch_start[s_end - s_begin] = count;
        }
        if (count > 0) {
          // Lanes past the count: copies of the last contact, computed and ignored.
          const Index padded = (count + kBatchLanes - 1) / kBatchLanes * kBatchLanes;
          for (int f = 0; f <= kBatchSz; ++f) {
            if (f >= gathered && f < kBatchLimit) continue;  // coefficients not gathered
            const double last = F[f][count - 1];
            for (Index c = count; c < padded; ++c) F[f][c] = last;
          }
          if (batch_law(fields, stride, count, uniform, dt, update_shear)) deep = 1;
        }
        // The i side of each contact into its pair's buffers and summed per sphere in pair
        // order (0 + f1 + f2 …), then the sphere's walls.
        auto store = [&](Index c) __attribute__((always_inline)) {
          const Index k = batch_pair[c];
          pair_force[k] = Vec3(F[kBatchFx][c], F[kBatchFy][c], F[kBatchFz][c]);
          pair_torque_j[k] = Vec3(F[kBatchTjx][c], F[kBatchTjy][c], F[kBatchTjz][c]);
          if constexpr (kFriction) shear[k] = Vec3(F[kBatchSx][c], F[kBatchSy][c], F[kBatchSz][c]);
          touching[k] = 1;
          return k;
        };
        if constexpr (kIndexed) {
          for (Index q = s_begin; q < s_end; ++q) {
            force[active[q]] = zero;
            torque[active[q]] = zero;
            touched[active[q]] = 0;
          }
          for (Index c = 0; c < count; ++c) {
            const Index i = first[store(c)];
            force[i] += Vec3(F[kBatchFx][c], F[kBatchFy][c], F[kBatchFz][c]);
            torque[i] += Vec3(F[kBatchTix][c], F[kBatchTiy][c], F[kBatchTiz][c]);
            touched[i] = 1;
          }
          if (cand_start[i_first] < cand_start[i_last + 1]) {  // some member has walls
            for (Index q = s_begin; q < s_end; ++q) {
              const Index i = active[q];
              wall_law(i, blk, force[i], torque[i], deep);
            }
          }
        } else {
          for (Index i = s_begin; i < s_end; ++i) {
            Vec3 f = zero, t = zero;
            for (Index c = batch_start[i - s_begin]; c < batch_start[i - s_begin + 1]; ++c) {
              store(c);
              f += Vec3(F[kBatchFx][c], F[kBatchFy][c], F[kBatchFz][c]);
              t += Vec3(F[kBatchTix][c], F[kBatchTiy][c], F[kBatchTiz][c]);
            }
            wall_law(i, blk, f, t, deep);
            force[i] = f;
            torque[i] = t;
          }
        }
      }
    }

    if (deep != 0) {
#pragma omp atomic write
      any_deep = 1;
    }
#pragma omp barrier

    // 2. The j side of every pair; gravity; clump members summed on their bodies.
    GatherSecondSides<kGravity, kIndexed>(a);
  }
  wc.FinishWallForces(n_blocks);
  return any_deep != 0;
}

// Bits of a table index: friction, rolling, limit_force, gravity, batched law.
constexpr ContactTerms TermsOf(unsigned bits) {
  return ContactTerms{(bits & 1u) != 0, (bits & 2u) != 0, (bits & 4u) != 0};
}

constexpr unsigned TableIndex(ContactTerms t, bool gravity, bool batched) {
  return (t.friction ? 1u : 0u) | (t.rolling ? 2u : 0u) | (t.limit_force ? 4u : 0u) |
         (gravity ? 8u : 0u) | (batched ? 16u : 0u);
}

template <bool kIndexed, bool kMembers, unsigned... kBits>
constexpr std::array<ContactKernel, sizeof...(kBits)> MakeKernelTable(
    std::integer_sequence<unsigned, kBits...>) {
  return {((kBits & 16u) != 0
               ? &ComputeContactForcesBatched<TermsOf(kBits), (kBits & 8u) != 0, kIndexed, kMembers>
               : &ComputeContactForces<TermsOf(kBits), (kBits & 8u) != 0, kIndexed, kMembers>)...};
}

// Every combination of ContactTerms × gravity × law path for plain spheres, instantiated once;
// the clump-member kernels (which add the weight per body: no gravity), visiting every member
// or the active ones, likewise.
constexpr auto kKernelTable =
    MakeKernelTable<false, false>(std::make_integer_sequence<unsigned, 32>{});
using NoGravityBits =
    std::integer_sequence<unsigned, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23>;
constexpr auto kMemberKernelTable = MakeKernelTable<false, true>(NoGravityBits{});
constexpr auto kIndexedKernelTable = MakeKernelTable<true, true>(NoGravityBits{});

}  // namespace

ContactKernel SelectContactKernel(ContactTerms terms, bool gravity, bool indexed, bool members) {
  const bool batched =
      SelectContactBatchLaw(terms.friction, terms.rolling, terms.limit_force) != nullptr;
  if ((indexed || members) && !gravity) {
    // Entries 0–7 unbatched, 8–15 batched.
    const unsigned entry = TableIndex(terms, false, false) + (batched ? 8u : 0u);
    return indexed ? kIndexedKernelTable[entry] : kMemberKernelTable[entry];
  }
  return kKernelTable[TableIndex(terms, gravity, batched)];
}

std::string ContactKernelName(bool clumps, ContactTerms terms, bool gravity) {
  return std::string(clumps ? "clumps" : "spheres") + (terms.friction ? "+friction" : "") +
         (terms.rolling ? "+rolling" : "") + (terms.limit_force ? "+limit_force" : "") +
         (gravity ? "+gravity" : "");
}

}  // namespace graindem
