// Optimised sphere filling: few overlapping spheres whose union best matches a solid, in the
// spirit of the multi-sphere shape generators that place spheres where the residual between
// the target and the current union is largest and then move them (greedy set covering over
// medial-axis candidates, followed by a local optimisation of centres and radii).
//
//   1. Voxelise: the solid bounded by a closed, outward-oriented triangle mesh is sampled on a
//      regular grid of spacing h = r_eq / voxels_per_radius. Each voxel gets its occupied
//      share t ∈ [0, 1] from 2 × 2 ray columns along z whose entry and exit points are exact
//      mesh intersections (so t is anti-aliased and the voxel moments follow the mesh's).
//   2. Signed distance: an exact Euclidean distance transform (Felzenszwalb–Huttenlocher) of
//      the inside and of the outside gives D(x) > 0 inside, < 0 outside (trilinear between
//      voxel centres). Medial candidates are the inside voxels where D has no ascent of slope
//      ≥ 0.8 towards any of the 26 neighbours (ridges of D, the medial axis), with D ≥ r_min.
//   3. Greedy placement: the candidate ball (centre, radius D) whose not-yet-covered voxels
//      gain most, Σ (2t − 1) (target gained minus outside covered: the symmetric difference
//      it removes), is added, until max_spheres or until no candidate removes more than
//      10⁻³ of the target's volume. Lazy evaluation (gains only fall as the union grows).
//   4. Local optimisation (Adam, a fixed number of steps with a decaying step) of every
//      centre and radius against E = Σ_v (φ_v − t_v)², where φ_v = σ(d_v / ε) is a smooth
//      occupancy of the union (d_v = max_i (r_i − |x_v − c_i|), ε = 0.4 h). Each step keeps
//      r_min ≤ r_i ≤ D(c_i) + protrusion: a member may reach at most `protrusion` beyond the
//      surface point nearest to its centre, since inscribed spheres always under-fill.
//   5. Pruning: a member whose removal raises E by less than 10⁻³ of the target's voxels is
//      dropped (a sphere gives one sphere), and the freed budget goes back to step 3 once.
//   6. Moment polish: one radius scale s and three stretches a_k of the centres along the
//      solid's principal axes, by damped Newton steps on the volume and principal moments of
//      the union (counted on 2^15 fixed Sobol points in the box) against the mesh's exact
//      ones, bounded to ±15 % and kept only when it lowers |δV| + mean |δI|.
// With a target accuracy the number of members grows in stages (1, 2, 3, … ×1.25) and stops at
// the first stage whose estimate (that of step 6) is within both targets. Deterministic: the
// seed only shifts the voxel grid by a fraction of a voxel, so different seeds give different
// but equivalent fillings and the same seed gives the same spheres, bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/geometry/sphere.h"
#include "engine/geometry/triangle_mesh.h"

namespace graindem {

// Which generator makes a template's member spheres.
enum class FillingMethod { kOptimized, kPaper };

const char* FillingMethodName(FillingMethod method);  // "optimized", "paper"
StatusOr<FillingMethod> ParseFillingMethod(const std::string& name);

struct OptimizedFillingParameters {
  int max_spheres = 30;                  // members at most, [1, 1000]
  double r_min = 0.10;                   // smallest member radius × r_eq, (0, 1)
  double protrusion = 0.10;              // × r_eq, [0, 0.5]
  double target_volume_deviation = 0.0;  // stop once |δV| ≤ this … (0: use max_spheres), [0, 1)
  double target_moment_deviation = 0.0;  // … and mean |δI| ≤ this (0: no moment target), [0, 1)
  int voxels_per_radius = 16;            // r_eq / h, [6, 40]
  int iterations = 100;                  // optimisation steps of the final stage, [0, 5000]
  std::uint64_t seed = 1;
};

// Errors name the field and its allowed range.
Status ValidateOptimizedFillingParameters(const OptimizedFillingParameters& p);

struct OptimizedFillingResult {
  std::vector<Sphere> spheres;  // in the coordinates of the mesh
  // The generator's own estimates (not the independent measure of a template): IoU on the
  // voxels, deviations on the Sobol points of step 6.
  double voxel_iou = 0.0;
  double voxel_volume_deviation = 0.0;  // signed, relative
  double voxel_moment_deviation = 0.0;  // mean |relative deviation| of the principal moments
  int candidates = 0;                   // medial candidate balls
  int stages = 0;                       // greedy + optimisation rounds
  int voxels = 0;                       // grid size
};

// `mesh` must be closed and outward-oriented (a watertight SH mesh is); `equivalent_radius`
// scales r_min, protrusion and the voxel size.
StatusOr<OptimizedFillingResult> FillOptimized(const TriangleMesh& mesh, double equivalent_radius,
                                               const OptimizedFillingParameters& parameters);

}  // namespace graindem
