#include "engine/shape/virtual_sand.h"

#include <Eigen/SVD>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/geometry/icosphere.h"
#include "engine/geometry/mass_properties.h"
#include "engine/shape/sh_fit.h"
#include "engine/shape/sh_mass_properties.h"
#include "engine/shape/sh_mesh.h"

namespace graindem {

StatusOr<ShSurface> NormaliseShape(const ShSurface& surface, int fit_level, double* r_eq) {
  const MassProperties mass = ShMassProperties(surface);
  if (!(mass.volume > 0.0)) return InvalidArgument("virtual sand: a source has no volume");
  const PrincipalFrame frame = ComputePrincipalFrame(mass.inertia);
  Mat3 axes = frame.axes;
  // Fix the sign of each axis by the third moment of the surface points along it.
  const TriangleMesh sphere = MakeUnitIcosphere(fit_level);
  for (int k = 0; k < 3; ++k) {
    double third = 0.0;
    for (const Vec3& u : sphere.vertices) {
      const double s = surface.SurfacePoint(u).dot(axes.col(k));
      third += s * s * s;
    }
    if (third < 0.0) axes.col(k) = -axes.col(k);
  }
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // stay a rotation
  std::vector<Vec3> points;
  points.reserve(sphere.vertices.size());
  for (const Vec3& u : sphere.vertices) points.push_back(surface.Radius(axes * u) * u);
  ShFitOptions fit;
  fit.degree = surface.degree();
  fit.center = Vec3::Zero();
  // The points are r(A u)·u: star-shaped about the centre by construction (the cell-based
  // check would only flag steep but valid radius functions).
  fit.require_star_shaped = false;
  auto fitted = FitShSurface(points, fit);
  if (!fitted.ok()) return fitted.status();
  const double r = std::cbrt(3.0 * mass.volume / (4.0 * std::numbers::pi));
  if (r_eq) *r_eq = r;
  return fitted->surface.Scaled(1.0 / r);
}

StatusOr<VirtualSand> GenerateVirtualSand(const std::vector<ShSurface>& sources,
                                          const VirtualSandOptions& o) {
  if (sources.size() < 2) return InvalidArgument("virtual sand: at least 2 source particles are needed");
  if (o.count < 0) return InvalidArgument("virtual sand: count must be >= 0");
  const int degree = sources.front().degree();
  std::vector<double> sizes;
  Eigen::MatrixXd x(static_cast<Eigen::Index>(sources.size()), static_cast<Eigen::Index>((degree + 1) * (degree + 1)));
  for (size_t i = 0; i < sources.size(); ++i) {
    if (sources[i].degree() != degree) {
      return InvalidArgument("virtual sand: source " + std::to_string(i) + " has degree " +
                             std::to_string(sources[i].degree()) + ", the first has " + std::to_string(degree));
    }
    double r_eq = 0.0;
    auto normal = NormaliseShape(sources[i], o.fit_level, &r_eq);
    if (!normal.ok()) return normal.status();
    x.row(static_cast<Eigen::Index>(i)) = normal->coefficients().transpose();
    sizes.push_back(r_eq);
  }
  VirtualSand out;
  out.mean = x.colwise().mean().transpose();
  const Eigen::MatrixXd centred = x.rowwise() - out.mean.transpose();
  Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  const double n1 = static_cast<double>(sources.size() - 1);
  Eigen::Index kept = 0;
  while (kept < s.size() && s[kept] > 1e-12 * s[0]) ++kept;
  out.components = svd.matrixV().leftCols(kept);
  out.variances = s.head(kept).array().square() / n1;

  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<size_t> pick(0, sizes.size() - 1);
  for (int p = 0; p < o.count; ++p) {
    bool accepted = false;
    for (int attempt = 0; attempt < o.max_tries && !accepted; ++attempt) {
      Eigen::VectorXd c = out.mean;
      for (Eigen::Index k = 0; k < kept; ++k) {
        c += normal(rng) * std::sqrt(out.variances[k]) * out.components.col(k);
      }
      const double size = sizes[pick(rng)];
      auto surface = ShSurface::Create(degree, c * size);
      if (!surface.ok()) return surface.status();
      if (MeshShSurface(surface.value(), o.probe_level).ok()) {
        out.particles.push_back(surface.value());
        accepted = true;
      } else {
        ++out.rejected;
      }
    }
    if (!accepted) {
      return FailedPrecondition("virtual sand: no star-shaped particle in " +
                                std::to_string(o.max_tries) + " draws; the source set is too varied for a Gaussian model");
    }
  }
  return out;
}

StatusOr<ShapeDescriptors> DescribeShape(const ShSurface& surface) {
  auto mesh = MeshShSurface(surface, 4);
  if (!mesh.ok()) return mesh.status();
  const MassProperties mass = ShMassProperties(surface);
  return ComputeShapeDescriptors(surface, mesh->mesh, mass, ComputePrincipalFrame(mass.inertia));
}

StatusOr<DescriptorStatistics> DescribeSet(const std::vector<ShSurface>& surfaces) {
  if (surfaces.empty()) return InvalidArgument("descriptor statistics of an empty set");
  std::vector<ShapeDescriptors> d;
  for (const ShSurface& s : surfaces) {
    auto one = DescribeShape(s);
    if (!one.ok()) return one.status();
    d.push_back(one.value());
  }
  auto stats = [&](auto get, double& mean, double& sd) {
    double sum = 0.0, sum2 = 0.0;
    for (const ShapeDescriptors& x : d) {
      sum += get(x);
      sum2 += get(x) * get(x);
    }
    const double n = static_cast<double>(d.size());
    mean = sum / n;
    sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : 0.0;
  };
  DescriptorStatistics s;
  stats([](const ShapeDescriptors& x) { return x.sphericity; }, s.mean_sphericity, s.std_sphericity);
  stats([](const ShapeDescriptors& x) { return x.elongation; }, s.mean_elongation, s.std_elongation);
  stats([](const ShapeDescriptors& x) { return x.flatness; }, s.mean_flatness, s.std_flatness);
  stats([](const ShapeDescriptors& x) { return x.convexity; }, s.mean_convexity, s.std_convexity);
  return s;
}

}  // namespace graindem
