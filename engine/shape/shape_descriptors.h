// Shape descriptors of a particle, as used to compare real and virtual sand:
//   equivalent diameter d_eq = (6V/π)^{1/3};
//   sphericity (Wadell) Ψ = π^{1/3} (6V)^{2/3} / A, 1 for a sphere;
//   principal dimensions L ≥ I ≥ S: extents of the surface along the principal axes;
//   elongation I/L and flatness S/I (Zingg-type ratios, 1 for a sphere);
//   convexity V / V_hull (solidity), 1 for a convex body.
#pragma once

#include "engine/core/status.h"
#include "engine/geometry/mass_properties.h"
#include "engine/geometry/triangle_mesh.h"
#include "engine/shape/sh_surface.h"

namespace graindem {

struct ShapeDescriptors {
  double volume = 0.0;               // [m³]
  double surface_area = 0.0;         // [m²]
  double equivalent_diameter = 0.0;  // [m]
  double sphericity = 0.0;
  double length = 0.0, width = 0.0, thickness = 0.0;  // L ≥ I ≥ S [m]
  double elongation = 0.0;  // I/L
  double flatness = 0.0;    // S/I
  double convexity = 0.0;   // V / V_hull
};

// `mass` and `frame` are the particle's exact mass properties and principal frame; `mesh`
// (its vertices) gives the principal extents and the convex hull; the area is integrated on
// the SH surface itself.
StatusOr<ShapeDescriptors> ComputeShapeDescriptors(const ShSurface& surface,
                                                   const TriangleMesh& mesh,
                                                   const MassProperties& mass,
                                                   const PrincipalFrame& frame);

}  // namespace graindem
