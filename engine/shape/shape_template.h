// A shape template: everything a specimen needs to insert clumps of one real particle, built
// by the pipeline SH surface → mesh → exact mass properties → OMCM clump → accuracy and
// fidelity (IoU, surface distances).
//
// Frames: the SH surface is kept in its source coordinates (centre = expansion origin). The
// body frame has its origin at the particle's centre of mass and its axes along the principal
// axes (ascending moments): x_source = body_origin + body_axes · x_body. Member spheres are
// stored in the body frame. Dynamics use the particle's exact volume and principal moments
// (ρ × particle_moments), never the clump's, as the paper recommends (§3.2).
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/geometry/mass_properties.h"
#include "engine/geometry/sphere.h"
#include "engine/shape/clump_accuracy.h"
#include "engine/shape/clump_fidelity.h"
#include "engine/shape/optimized_filling.h"
#include "engine/shape/sampled_mass_properties.h"
#include "engine/shape/shape_descriptors.h"
#include "engine/shape/sh_surface.h"
#include "engine/shape/sphere_filling.h"

namespace graindem {

// Icosphere level of the surface the optimised filling voxelises (the template's mesh_level
// when that is finer).
inline constexpr int kOptimizedFillingMeshLevel = 4;

struct ShapeTemplateOptions {
  int mesh_level = 4;  // icosphere level of the surface vertices used by the filling
  // Which generator fills the particle: the optimised filling (default) or the paper's
  // Ferellec–McDowell filling with `filling`.
  FillingMethod method = FillingMethod::kOptimized;
  OptimizedFillingParameters optimized;  // method kOptimized
  SphereFillingParameters filling;       // method kPaper
  // Clump mass properties: quasi-Monte Carlo for the reported deviations…
  SamplingOptions clump_sampling{SamplingMethod::kQuasiMonteCarlo, 1 << 13, 16, 1};
  // …and the paper's plain Monte Carlo (N = 10 000 in its §3.2) for comparison.
  SamplingOptions paper_monte_carlo{SamplingMethod::kMonteCarlo, 10000, 8, 1};
};

struct ShapeTemplate {
  std::string name;
  std::string source;  // file or description it was built from
  ShSurface surface;   // source frame [m]
  int mesh_level = 0;
  FillingMethod method = FillingMethod::kPaper;
  OptimizedFillingParameters optimized;  // method kOptimized
  SphereFillingParameters filling;       // method kPaper

  MassProperties particle;         // exact (quadrature), source frame, per unit density
  PrincipalFrame particle_frame;   // principal moments [m⁵] and axes in the source frame
  Vec3 body_origin = Vec3::Zero();  // centre of mass in the source frame
  Mat3 body_axes = Mat3::Identity();

  std::vector<Sphere> spheres;  // body frame
  SampledMassProperties clump;               // body frame, clump_sampling
  SampledMassProperties clump_monte_carlo;   // body frame, paper_monte_carlo
  ClumpAccuracy accuracy;                    // from `clump`
  ClumpAccuracy accuracy_monte_carlo;        // from `clump_monte_carlo`
  ClumpFidelity fidelity;                    // IoU, surface distances, smallest member
  ShapeDescriptors descriptors;
  int sampled_vertices = 0;
  double build_seconds = 0.0;
};

StatusOr<ShapeTemplate> BuildShapeTemplate(const ShSurface& surface, const std::string& name,
                                           const std::string& source,
                                           const ShapeTemplateOptions& options = {});

// Mass properties of a clump by sampling its bounding box.
SampledMassProperties ClumpMassProperties(const std::vector<Sphere>& spheres,
                                          const SamplingOptions& options);

}  // namespace graindem
