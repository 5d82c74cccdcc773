#include "engine/shape/sh_mesh.h"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <numbers>

#include "engine/geometry/icosphere.h"

namespace graindem {

StatusOr<ShMesh> MeshShSurface(const ShSurface& surface, int level) {
  if (level < 0 || level > 7) {
    return InvalidArgument("SH mesh: icosphere level must be in 0..7, got " + std::to_string(level));
  }
  if (surface.coefficients().size() == 0) return InvalidArgument("SH mesh: the surface has no coefficients");
  // Probe one level finer than the mesh so a thin negative lobe between vertices is not missed.
  const TriangleMesh probe = MakeUnitIcosphere(level + 1);
  double r_min = std::numeric_limits<double>::infinity();
  Vec3 worst = Vec3::UnitZ();
  for (const Vec3& u : probe.vertices) {
    const double r = surface.Radius(u);
    if (r < r_min) r_min = r, worst = u;
  }
  const double r_mean = surface.coefficients()[0] / std::sqrt(4.0 * std::numbers::pi);
  if (!(r_min > 1e-9 * std::abs(r_mean))) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "SH mesh: the surface is not star-shaped about its centre: the radius is %.4g m "
                  "(not positive) at θ = %.1f°, φ = %.1f°",
                  r_min, std::acos(std::clamp(worst.z(), -1.0, 1.0)) * 180.0 / std::numbers::pi,
                  std::atan2(worst.y(), worst.x()) * 180.0 / std::numbers::pi);
    return FailedPrecondition(buf);
  }
  ShMesh out;
  out.level = level;
  out.mesh = MakeUnitIcosphere(level);
  out.outward_normals.resize(out.mesh.vertices.size());
  for (size_t i = 0; i < out.mesh.vertices.size(); ++i) {
    const Vec3 u = out.mesh.vertices[i];
    const ShRadiusAndGradient g = surface.RadiusAndGradient(u);
    out.mesh.vertices[i] = g.radius * u;
    out.outward_normals[i] = (u - g.surface_gradient / g.radius).normalized();
  }
  return out;
}

}  // namespace graindem
