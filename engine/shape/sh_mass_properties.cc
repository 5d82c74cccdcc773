#include "engine/shape/sh_mass_properties.h"

#include <cmath>
#include <numbers>

#include "engine/shape/gauss_legendre.h"
#include "engine/shape/real_spherical_harmonics.h"

namespace graindem {
namespace {

// Calls f(u, weight) for the product rule with n_theta Gauss nodes and n_phi azimuths.
template <class F>
void ForEachDirection(int n_theta, int n_phi, F&& f) {
  const GaussLegendreRule rule = MakeGaussLegendreRule(n_theta);
  const double w_phi = 2.0 * std::numbers::pi / n_phi;
  for (int i = 0; i < n_theta; ++i) {
    const double z = rule.nodes[static_cast<size_t>(i)];
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    for (int j = 0; j < n_phi; ++j) {
      const double phi = (j + 0.5) * w_phi;
      f(Vec3(s * std::cos(phi), s * std::sin(phi), z), rule.weights[static_cast<size_t>(i)] * w_phi);
    }
  }
}

}  // namespace

MassProperties ShMassProperties(const ShSurface& surface) {
  const int l = surface.degree();
  const int n_phi = 5 * l + 3;
  const int n_theta = (5 * l + 4) / 2;
  VolumeMoments m;
  ForEachDirection(n_theta, n_phi, [&](const Vec3& u, double w) {
    const double r = surface.Radius(u);
    const double r3 = r * r * r;
    m.volume += w * r3 / 3.0;
    m.first += (w * r3 * r / 4.0) * u;
    m.second += (w * r3 * r * r / 5.0) * (u * u.transpose());
  });
  return MassPropertiesFromMoments(m);
}

double ShSurfaceArea(const ShSurface& surface, int refinement) {
  const int l = std::max(surface.degree(), 1);
  const int n_phi = refinement * (5 * l + 3);
  const int n_theta = refinement * (5 * l + 4) / 2;
  double area = 0.0;
  ForEachDirection(n_theta, n_phi, [&](const Vec3& u, double w) {
    const ShRadiusAndGradient g = surface.RadiusAndGradient(u);
    // Area element of the radial graph x = r(u) u: r √(r² + |∇_s r|²) dΩ.
    area += w * g.radius * std::sqrt(g.radius * g.radius + g.surface_gradient.squaredNorm());
  });
  return area;
}

}  // namespace graindem
