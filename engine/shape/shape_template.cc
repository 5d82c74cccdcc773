#include "engine/shape/shape_template.h"

#include <chrono>
#include <cmath>
#include <numbers>

#include "engine/shape/clump.h"
#include "engine/shape/sh_mass_properties.h"
#include "engine/shape/sh_mesh.h"

namespace graindem {

SampledMassProperties ClumpMassProperties(const std::vector<Sphere>& spheres,
                                          const SamplingOptions& options) {
  Clump clump{spheres};
  return SampleMassProperties(clump.BoundingBox(), [&clump](const Vec3& p) { return clump.Contains(p); },
                              options);
}

StatusOr<ShapeTemplate> BuildShapeTemplate(const ShSurface& surface, const std::string& name,
                                           const std::string& source,
                                           const ShapeTemplateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto mesh = MeshShSurface(surface, options.mesh_level);
  if (!mesh.ok()) return Status(mesh.status().code(), name + ": " + mesh.status().message());

  ShapeTemplate t;
  t.name = name;
  t.source = source;
  t.surface = surface;
  t.mesh_level = options.mesh_level;
  t.filling = options.filling;
  t.particle = ShMassProperties(surface);
  if (!(t.particle.volume > 0)) return FailedPrecondition(name + ": the SH surface has no volume");
  t.particle_frame = ComputePrincipalFrame(t.particle.inertia);
  t.body_origin = t.particle.centroid;
  t.body_axes = t.particle_frame.axes;

  const double r_eq = std::cbrt(3.0 * t.particle.volume / (4.0 * std::numbers::pi));
  t.method = options.method;
  if (options.method == FillingMethod::kPaper) {
    std::vector<Vec3> inward(mesh->outward_normals.size());
    for (size_t i = 0; i < inward.size(); ++i) inward[i] = -mesh->outward_normals[i];
    auto filled = FillWithSpheres(mesh->mesh.vertices, inward, r_eq, options.filling);
    if (!filled.ok()) return Status(filled.status().code(), name + ": " + filled.status().message());
    t.sampled_vertices = filled->sampled;
    for (const Sphere& s : filled->spheres) {
      t.spheres.push_back({t.body_axes.transpose() * (s.center - t.body_origin), s.radius});
    }
  } else {
    t.optimized = options.optimized;
    // The voxelised solid needs a fine enough surface whatever level the template records.
    StatusOr<ShMesh> fine = options.mesh_level >= kOptimizedFillingMeshLevel
                                ? StatusOr<ShMesh>(mesh.value())
                                : MeshShSurface(surface, kOptimizedFillingMeshLevel);
    if (!fine.ok()) return Status(fine.status().code(), name + ": " + fine.status().message());
    TriangleMesh body = fine->mesh;
    for (Vec3& v : body.vertices) v = t.body_axes.transpose() * (v - t.body_origin);
    auto filled = FillOptimized(body, r_eq, options.optimized);
    if (!filled.ok()) return Status(filled.status().code(), name + ": " + filled.status().message());
    t.spheres = filled->spheres;
  }

  t.clump = ClumpMassProperties(t.spheres, options.clump_sampling);
  t.clump_monte_carlo = ClumpMassProperties(t.spheres, options.paper_monte_carlo);
  t.accuracy = CompareClumpWithParticle(t.clump, t.particle, t.particle_frame);
  t.accuracy_monte_carlo = CompareClumpWithParticle(t.clump_monte_carlo, t.particle, t.particle_frame);
  t.fidelity = MeasureClumpFidelity(surface, t.body_origin, t.body_axes, t.spheres, r_eq);
  auto descriptors = ComputeShapeDescriptors(surface, mesh->mesh, t.particle, t.particle_frame);
  if (!descriptors.ok()) return Status(descriptors.status().code(), name + ": " + descriptors.status().message());
  t.descriptors = descriptors.value();
  t.build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

}  // namespace graindem
