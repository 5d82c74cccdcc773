// Synthetic µCT scans of known particles, for tests and benchmarks: SH particles placed in a
// volume, voxelised with partial-volume grey values, blurred by a Gaussian point-spread
// function and given Gaussian noise — the artefacts a real scan has at the grain surfaces.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/imaging/volume.h"
#include "engine/shape/sh_surface.h"

namespace graindem::imaging {

// r(θ, φ) tabulated on a regular θ–φ grid and interpolated bilinearly: the many radius queries
// of voxelisation at a fraction of the cost of summing the harmonics. With 128 × 256 nodes the
// interpolation error of a degree-15 sand particle is far below a voxel.
class RadiusTable {
 public:
  explicit RadiusTable(const ShSurface& surface, int n_theta = 128, int n_phi = 256);
  double Radius(const Vec3& direction) const;
  bool Contains(const Vec3& point) const { return point.norm() <= Radius(point); }
  double max_radius() const { return max_radius_; }

 private:
  int n_theta_, n_phi_;
  std::vector<double> r_;  // (n_theta + 1) × (n_phi + 1), θ rows from 0 to π, φ from 0 to 2π
  double max_radius_ = 0.0;
};

struct PhantomParticle {
  ShSurface surface;        // about its expansion centre [m]
  Vec3 centre_m = Vec3::Zero();  // where that centre sits in the scan frame [m]
};

struct PhantomOptions {
  std::uint16_t background = 10000;  // grey value of the pore space
  std::uint16_t solid = 40000;       // grey value of a grain
  int supersampling = 4;             // sub-voxels per axis in voxels cut by a surface
  double blur_sigma_voxels = 0.8;    // Gaussian point-spread function (0: none)
  double noise_sigma = 1500.0;       // Gaussian noise, in grey values (0: none)
  std::uint64_t seed = 1;
};

// Grey volume of the particles (a voxel covered by several particles counts once).
GreyVolume RenderPhantom(const Grid& grid, const std::vector<PhantomParticle>& particles,
                         const PhantomOptions& options = {});

// Solid fraction of each voxel (before blur and noise): the ground truth of RenderPhantom.
Volume<float> PhantomOccupancy(const Grid& grid, const std::vector<PhantomParticle>& particles,
                               int supersampling);

// Distance between the centres of `a` and `b`, with b displaced from a along `direction`, at
// which the two surfaces just touch (found by bisection on the overlap of their surface
// samples, to 1e-4 of the radii).
double TouchingDistance(const ShSurface& a, const ShSurface& b, const Vec3& direction);

}  // namespace graindem::imaging
