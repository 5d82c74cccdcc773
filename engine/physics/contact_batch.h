// The Hertz–Mindlin law of hertz_mindlin.h evaluated for a batch of touching pairs at once, in
// SIMD lanes (AVX2: four contacts per instruction), with the same operations in the same order
// as the scalar law: IEEE arithmetic and square roots are exact per lane and nothing is fused
// (this file's translation unit is compiled with -ffp-contract=off), and the sliding/sticking
// and rolling branches become lane selects of the same expressions. So the batched kernel gives
// results bitwise identical to the scalar kernel (bench_trajectory_digest checks it), and the
// instruction-set path never changes a trajectory.
//
// The force kernel (contact_kernels.cc) fills a batch field by field for one block of spheres
// (scalar loads: the data of a contact is scattered over its two spheres), evaluates the law
// here, and sums the results in pair order exactly as the scalar kernel does.
//
// The instruction set is chosen once per process: AVX2 where the CPU has it (the Debian build
// targets generic x86-64, so this is a runtime check), else the scalar kernel. The environment
// variable GRAINDEM_CONTACT_ISA=scalar forces the scalar kernel (for comparisons).
#pragma once

#include <cstdint>

namespace graindem {

// Fields of a batch; each is an array of `stride` doubles (stride a multiple of 4; lanes past
// the count hold copies of the last contact and are ignored).
enum ContactBatchField : int {
  kBatchDx, kBatchDy, kBatchDz,  // in: xi − xj [m]
  kBatchRsq,                     // in: |xi − xj|² [m²]
  kBatchRadI, kBatchRadJ,        // in: radii [m]
  kBatchMassI, kBatchMassJ,      // in: the masses the contact moves [kg]
  kBatchVx, kBatchVy, kBatchVz,  // in: vi − vj [m/s]
  kBatchWix, kBatchWiy, kBatchWiz, kBatchWjx, kBatchWjy, kBatchWjz,  // in: ω [rad/s]
  kBatchYEff, kBatchGEff, kBatchBeta, kBatchStSn, kBatchMu, kBatchMuR,  // in: pair coefficients
  kBatchLimit,                   // in: the smaller overlap limit of the two spheres [m]
  kBatchSx, kBatchSy, kBatchSz,  // in/out: tangential history [m]
  kBatchFx, kBatchFy, kBatchFz,  // out: force on i [N]
  kBatchTix, kBatchTiy, kBatchTiz, kBatchTjx, kBatchTjy, kBatchTjz,  // out: torques [N m]
  kBatchFields
};

inline constexpr std::int32_t kBatchLanes = 4;

// Evaluates the law for contacts [0, count) of the batch at `fields` (field f starts at
// fields + f * stride). `uniform`, when not null, holds the six pair coefficients shared by every
// contact (in field order, kBatchYEff … kBatchMuR: one material for all spheres), and those
// fields are not read. Returns true when some contact overlapped by at least its limit.
using ContactBatchLaw = bool (*)(double* fields, std::int32_t stride, std::int32_t count,
                                 const double* uniform, double dt, bool update_shear);

// The AVX2 law for these terms, or null when the CPU lacks AVX2 or the scalar path is forced.
ContactBatchLaw SelectContactBatchLaw(bool friction, bool rolling, bool limit_force);

// "avx2" or "scalar": the path SelectContactBatchLaw takes in this process.
const char* ContactInstructionSet();

// For tests and benchmarks: force the scalar path (true) or allow AVX2 where available (false).
// Worlds choose their kernel when built or when their materials/settings change.
void ForceScalarContacts(bool scalar);

}  // namespace graindem
