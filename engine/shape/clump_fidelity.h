// How closely a clump's union of spheres follows its grain's surface, measured independently of
// the generator that made it (for any filling method):
//   * intersection over union IoU = |G ∩ C| / |G ∪ C| of grain G (the exact SH inside test) and
//     clump C, by randomised quasi-Monte Carlo in a box holding both, with its standard error
//     from the spread of independent replicas;
//   * the largest distance from the grain surface to the clump surface, and from the clump
//     surface to the grain surface (a two-sided Hausdorff distance of the two boundaries), in
//     units of r_eq. The grain surface is sampled at the vertices of a level-5 icosphere
//     (10 242 points, r(u)·u), the clump surface at the exposed points of a spiral lattice on
//     each member (spacing 0.04 r_eq, points inside another member dropped). A grain point
//     outside the clump uses the exact distance min_i(|p − c_i| − r_i); other pairs use the
//     nearest sampled point, so the figures are upper bounds within about half a spacing;
//   * the smallest member radius, × r_eq.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/geometry/sphere.h"
#include "engine/geometry/vec.h"
#include "engine/shape/sh_surface.h"

namespace graindem {

struct ClumpFidelity {
  double iou = 0.0;
  double iou_standard_error = 0.0;
  double grain_to_clump =
      0.0;  // max over the grain surface of the distance to the clump surface, × r_eq
  double clump_to_grain =
      0.0;  // max over the clump surface of the distance to the grain surface, × r_eq
  double smallest_radius = 0.0;  // smallest member radius, × r_eq
  bool measured = false;         // false for libraries written before these figures were kept
};

struct ClumpFidelityOptions {
  std::int64_t iou_points_per_replica = 1 << 12;
  int iou_replicas = 8;
  std::uint64_t seed = 1;
  int surface_level = 5;
  double clump_spacing = 0.04;  // × r_eq
};

// `spheres` are in the body frame: x_source = body_origin + body_axes · x_body; `surface` is in
// the source frame.
ClumpFidelity MeasureClumpFidelity(const ShSurface& surface, const Vec3& body_origin,
                                   const Mat3& body_axes, const std::vector<Sphere>& spheres,
                                   double equivalent_radius,
                                   const ClumpFidelityOptions& options = {});

}  // namespace graindem
