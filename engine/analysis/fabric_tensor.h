// Fabric tensor of a set of contact normals and its anisotropy (paper §5.2, Fig. 11).
//
// 3D: φ_ij = (1/N) Σ n_i n_j (trace 1). Its deviator φ' = φ − I/3 defines the second-order
// approximation of the normal distribution E(n) = (1 + a_ij n_i n_j)/(4π) with a_ij = 15/2 φ'_ij
// (Ouadfel & Rothenburg 2001); the anisotropy intensity is a = √(3/2 a_ij a_ij). It is 0 for an
// isotropic set and largest, 15/2 · √(3/2 · 2/3) = 7.5, for parallel normals (|φ'| ≤ √(2/3) for
// any set, reached only when all normals are parallel).
//
// In the shear plane (x = shear direction, z = vertical), as drawn in the paper's polar
// diagrams: the normals are projected on the x–z plane and renormalised, φ2D = (1/N) Σ m m^T,
// E(θ) = (1 + a2 cos 2(θ − θ_a))/(2π) with a2 = 2(λ1 − λ2) (λ1 ≥ λ2, λ1 + λ2 = 1): 0 for an
// isotropic set, 2 for parallel normals. θ_a is the principal direction, measured from +x
// towards +z, in [0°, 180°).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/geometry/vec.h"

namespace graindem {

struct Fabric {
  std::int64_t count = 0;
  Mat3 tensor = Mat3::Zero();     // φ_ij
  Vec3 eigenvalues = Vec3::Zero();  // ascending
  Vec3 principal_direction = Vec3::UnitZ();  // eigenvector of the largest eigenvalue
  double anisotropy = 0.0;        // a = √(3/2 a_ij a_ij), in [0, 7.5]
  double anisotropy_shear_plane = 0.0;      // a2 in [0, 2]
  double principal_angle_shear_plane_deg = 0.0;  // θ_a in [0, 180)
};

Fabric ComputeFabric(const std::vector<Vec3>& normals);

}  // namespace graindem
