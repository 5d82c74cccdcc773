// Virtual sand (the idea of the paper's ref. [18]): any number of new, distinct, star-shaped
// particles that keep the shape statistics of a set of real ones.
//
// 1. Normalise each source: rotate it into its principal frame (r'(u) = r(A u), axes signed so
//    that the third moment of the surface along each is ≥ 0, so that mirror-equal particles
//    map to the same coefficients), refit at the same degree, and divide by its equivalent
//    radius r_eq = (3V/4π)^(1/3). What is left is shape only: no size, no orientation.
// 2. PCA of the normalised coefficient vectors: mean μ, principal directions v_k, variances λ_k.
// 3. Sample c = μ + Σ_k z_k √λ_k v_k with z_k ~ N(0, 1) (a Gaussian model of the shape
//    distribution), scale by the equivalent radius of a source drawn at random, and keep it only
//    if it is star-shaped (r > 0 everywhere on a probe mesh); otherwise draw again.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/core/status.h"
#include "engine/shape/sh_surface.h"
#include "engine/shape/shape_descriptors.h"

namespace graindem {

struct VirtualSandOptions {
  int count = 100;
  std::uint64_t seed = 1;
  int fit_level = 4;          // icosphere level of the refit points (2562 at level 4)
  int probe_level = 4;        // icosphere level of the star-shape check
  int max_tries = 50;         // draws per particle before giving up
};

struct VirtualSand {
  std::vector<ShSurface> particles;  // principal frame, sizes of the sources
  Eigen::VectorXd mean;              // normalised coefficients
  Eigen::MatrixXd components;        // columns v_k
  Eigen::VectorXd variances;         // λ_k
  int rejected = 0;                  // draws that were not star-shaped
};

// The source in its principal frame, refitted, divided by its equivalent radius; `r_eq` out.
StatusOr<ShSurface> NormaliseShape(const ShSurface& surface, int fit_level, double* r_eq);

StatusOr<VirtualSand> GenerateVirtualSand(const std::vector<ShSurface>& sources,
                                          const VirtualSandOptions& options);

// Descriptors of a surface (mesh level 4): for comparing generated and source particles.
StatusOr<ShapeDescriptors> DescribeShape(const ShSurface& surface);

struct DescriptorStatistics {
  double mean_sphericity = 0.0, std_sphericity = 0.0;
  double mean_elongation = 0.0, std_elongation = 0.0;
  double mean_flatness = 0.0, std_flatness = 0.0;
  double mean_convexity = 0.0, std_convexity = 0.0;
};
StatusOr<DescriptorStatistics> DescribeSet(const std::vector<ShSurface>& surfaces);

}  // namespace graindem
