#include "engine/shape/shape_descriptors.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <cmath>
#include <numbers>

#include "engine/geometry/convex_hull.h"
#include "engine/geometry/mesh_mass_properties.h"
#include "engine/shape/sh_mass_properties.h"

namespace graindem {

StatusOr<ShapeDescriptors> ComputeShapeDescriptors(const ShSurface& surface,
                                                   const TriangleMesh& mesh,
                                                   const MassProperties& mass,
                                                   const PrincipalFrame& frame) {
  if (!(mass.volume > 0)) return InvalidArgument("shape descriptors: volume must be positive");
  ShapeDescriptors d;
  d.volume = mass.volume;
  d.surface_area = ShSurfaceArea(surface);
  d.equivalent_diameter = std::cbrt(6.0 * mass.volume / std::numbers::pi);
  d.sphericity = std::cbrt(std::numbers::pi) * std::pow(6.0 * mass.volume, 2.0 / 3.0) / d.surface_area;
  Vec3 lower = Vec3::Constant(std::numeric_limits<double>::infinity()), upper = -lower;
  for (const Vec3& v : mesh.vertices) {
    const Vec3 local = frame.axes.transpose() * (v - mass.centroid);
    lower = lower.cwiseMin(local);
    upper = upper.cwiseMax(local);
  }
  Vec3 extent = upper - lower;
  std::sort(extent.data(), extent.data() + 3, std::greater<>());
  d.length = extent[0];
  d.width = extent[1];
  d.thickness = extent[2];
  d.elongation = d.width / d.length;
  d.flatness = d.thickness / d.width;
  auto hull = ConvexHull(mesh.vertices);
  if (!hull.ok()) return hull.status();
  // The hull of the mesh vertices against the mesh volume: both polyhedral, so the mesh's
  // chordal error cancels to first order in the ratio.
  d.convexity = MeshMassProperties(mesh).volume / MeshMassProperties(hull.value()).volume;
  return d;
}

}  // namespace graindem
