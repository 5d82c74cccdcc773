#include "engine/analysis/fabric_tensor.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

namespace graindem {

Fabric ComputeFabric(const std::vector<Vec3>& normals) {
  Fabric f;
  f.count = static_cast<std::int64_t>(normals.size());
  if (normals.empty()) return f;
  Mat3 phi = Mat3::Zero();
  Eigen::Matrix2d phi2 = Eigen::Matrix2d::Zero();
  std::int64_t in_plane = 0;
  for (const Vec3& n : normals) {
    const Vec3 u = n.normalized();
    phi += u * u.transpose();
    const Eigen::Vector2d m(u.x(), u.z());
    const double len = m.norm();
    if (len > 1e-12) {
      const Eigen::Vector2d mu = m / len;
      phi2 += mu * mu.transpose();
      ++in_plane;
    }
  }
  phi /= static_cast<double>(normals.size());
  f.tensor = phi;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(phi);
  f.eigenvalues = eig.eigenvalues();
  f.principal_direction = eig.eigenvectors().col(2);
  const Mat3 dev = phi - Mat3::Identity() / 3.0;
  const Mat3 a = 7.5 * dev;
  f.anisotropy = std::sqrt(1.5 * a.cwiseProduct(a).sum());
  if (in_plane > 0) {
    phi2 /= static_cast<double>(in_plane);
    // Closed form for a symmetric 2×2: λ1 − λ2 = √((φxx − φzz)² + 4 φxz²), major axis at
    // θ = ½ atan2(2 φxz, φxx − φzz).
    const double diff = phi2(0, 0) - phi2(1, 1);
    const double off = phi2(0, 1);
    f.anisotropy_shear_plane = 2.0 * std::sqrt(diff * diff + 4.0 * off * off);
    double theta = 0.5 * std::atan2(2.0 * off, diff) * 180.0 / std::numbers::pi;
    if (theta < 0.0) theta += 180.0;
    if (theta >= 180.0) theta -= 180.0;
    f.principal_angle_shear_plane_deg = theta;
  }
  return f;
}

}  // namespace graindem
