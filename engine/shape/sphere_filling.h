// Overlapping multi-sphere clump by the sphere filling of Ferellec & McDowell, as the paper
// describes it (§3.1):
//   1. take the surface vertices of the SH mesh with their inward normals;
//   2. pick a start vertex A at random; the sphere tangent to the surface at A has its centre
//      on the inward normal n, A + r n, and grows until it touches another vertex B. For a
//      vertex B the touching radius solves |A + r n − B| = r, i.e.
//        r_B = |AB|² / (2 AB·n)   (AB·n > 0),
//      so the sphere is the smallest r_B over all other vertices; A and B then leave the set of
//      start candidates;
//   3. repeat from the remaining vertices;
//   4. the accepted spheres form the rigid clump.
// Constraints (paper): (1) a start vertex closer than d_min to the surface of an existing
// sphere (or inside one) is skipped; (2) spheres smaller than r_min are rejected; (3) the loop
// ends once p_max × (vertex count) start vertices have been sampled.
// d_min and r_min are given as fractions of the particle's equivalent-sphere radius
// r_eq = (3V/4π)^{1/3}, so one parameter set fits particles of every size.
//
// Besides the paper's random order, kLargestFirst computes the tangent sphere of every vertex
// first and accepts them in decreasing radius under the same constraints: large spheres fill
// the core with few members, which reaches a given volume accuracy with fewer spheres.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/geometry/sphere.h"
#include "engine/geometry/vec.h"

namespace graindem {

enum class FillingOrder { kRandom, kLargestFirst };

const char* FillingOrderName(FillingOrder order);
StatusOr<FillingOrder> ParseFillingOrder(const std::string& name);

struct SphereFillingParameters {
  double d_min = 0.05;   // × r_eq
  double r_min = 0.10;   // × r_eq
  double p_max = 0.20;   // share of vertices sampled as start vertices, (0, 1]
  std::uint64_t seed = 1;
  FillingOrder order = FillingOrder::kRandom;
  int max_spheres = 0;   // 0: no limit besides p_max
};

Status ValidateSphereFillingParameters(const SphereFillingParameters& p);

struct SphereFillingResult {
  std::vector<Sphere> spheres;  // in the coordinates of the input vertices
  int sampled = 0;               // start vertices tried
  int rejected_near_existing = 0;
  int rejected_small = 0;
};

// `vertices` and `inward_normals` (unit) describe the closed surface; `equivalent_radius`
// scales d_min and r_min. Reproducible: the same inputs and seed give the same spheres.
StatusOr<SphereFillingResult> FillWithSpheres(const std::vector<Vec3>& vertices,
                                              const std::vector<Vec3>& inward_normals,
                                              double equivalent_radius,
                                              const SphereFillingParameters& parameters);

}  // namespace graindem
