#include "engine/imaging/phantom.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "engine/geometry/icosphere.h"

namespace graindem::imaging {

RadiusTable::RadiusTable(const ShSurface& surface, int n_theta, int n_phi)
    : n_theta_(n_theta), n_phi_(n_phi), r_(static_cast<std::size_t>((n_theta + 1) * (n_phi + 1))) {
  for (int i = 0; i <= n_theta_; ++i) {
    const double theta = std::numbers::pi * i / n_theta_;
    for (int j = 0; j <= n_phi_; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / n_phi_;
      const Vec3 u(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const double r = surface.Radius(u);
      r_[static_cast<std::size_t>(i * (n_phi_ + 1) + j)] = r;
      max_radius_ = std::max(max_radius_, r);
    }
  }
  max_radius_ = std::max(max_radius_, surface.BoundingRadius());
}

double RadiusTable::Radius(const Vec3& d) const {
  const double norm = d.norm();
  if (norm == 0.0) return r_[0];
  const double theta = std::acos(std::clamp(d.z() / norm, -1.0, 1.0));
  double phi = std::atan2(d.y(), d.x());
  if (phi < 0.0) phi += 2.0 * std::numbers::pi;
  const double ti = theta / std::numbers::pi * n_theta_, pj = phi / (2.0 * std::numbers::pi) * n_phi_;
  const int i = std::min(static_cast<int>(ti), n_theta_ - 1), j = std::min(static_cast<int>(pj), n_phi_ - 1);
  const double a = ti - i, b = pj - j;
  auto at = [&](int ii, int jj) { return r_[static_cast<std::size_t>(ii * (n_phi_ + 1) + jj)]; };
  return (1 - a) * ((1 - b) * at(i, j) + b * at(i, j + 1)) + a * ((1 - b) * at(i + 1, j) + b * at(i + 1, j + 1));
}

Volume<float> PhantomOccupancy(const Grid& g, const std::vector<PhantomParticle>& particles, int supersampling) {
  Volume<float> occupancy(g, 0.0f);
  const double s = g.voxel_size_m;
  const int m = std::max(1, supersampling);
  const double half_diagonal = 0.5 * std::sqrt(3.0) * s;
  for (const PhantomParticle& p : particles) {
    const RadiusTable table(p.surface);
    const double reach = table.max_radius() + s;
    std::int64_t lo[3], hi[3];
    const std::int64_t n[3] = {g.nx, g.ny, g.nz};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((p.centre_m[a] - reach) / s)));
      hi[a] = std::min<std::int64_t>(n[a] - 1, static_cast<std::int64_t>(std::ceil((p.centre_m[a] + reach) / s)));
    }
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
        for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
          const Vec3 c = g.Centre(x, y, z) - p.centre_m;
          const double rho = c.norm();
          const double r = table.Radius(c);
          float fraction = 0.0f;
          if (rho + half_diagonal <= r) {
            fraction = 1.0f;
          } else if (rho - half_diagonal < r) {
            int inside = 0;
            for (int k = 0; k < m; ++k) {
              for (int j = 0; j < m; ++j) {
                for (int i = 0; i < m; ++i) {
                  const Vec3 q = c + s * Vec3((i + 0.5) / m - 0.5, (j + 0.5) / m - 0.5, (k + 0.5) / m - 0.5);
                  inside += table.Contains(q) ? 1 : 0;
                }
              }
            }
            fraction = static_cast<float>(inside) / static_cast<float>(m * m * m);
          }
          float& o = occupancy(x, y, z);
          o = std::max(o, fraction);
        }
      }
    }
  }
  return occupancy;
}

GreyVolume RenderPhantom(const Grid& g, const std::vector<PhantomParticle>& particles, const PhantomOptions& o) {
  Volume<float> f = PhantomOccupancy(g, particles, o.supersampling);
  const float bg = o.background, contrast = static_cast<float>(o.solid) - static_cast<float>(o.background);
  for (float& v : f.data) v = bg + contrast * v;
  if (o.blur_sigma_voxels > 0.0) {
    const int radius = static_cast<int>(std::ceil(3.0 * o.blur_sigma_voxels));
    std::vector<float> kernel(static_cast<std::size_t>(2 * radius + 1));
    float sum = 0.0f;
    for (int k = -radius; k <= radius; ++k) {
      const float w = static_cast<float>(std::exp(-0.5 * k * k / (o.blur_sigma_voxels * o.blur_sigma_voxels)));
      kernel[static_cast<std::size_t>(k + radius)] = w;
      sum += w;
    }
    for (float& w : kernel) w /= sum;
    const std::int64_t n[3] = {g.nx, g.ny, g.nz};
    const std::int64_t stride[3] = {1, g.nx, g.nx * g.ny};
    for (int axis = 0; axis < 3; ++axis) {
      const std::int64_t len = n[axis];
      const std::int64_t lines = g.size() / len;
#pragma omp parallel
      {
        std::vector<float> line(static_cast<std::size_t>(len));
#pragma omp for schedule(static)
        for (std::int64_t l = 0; l < lines; ++l) {
          // Start of line l: the index with coordinate 0 along `axis`.
          std::int64_t start = 0;
          if (axis == 0) start = l * g.nx;
          if (axis == 1) start = (l % g.nx) + (l / g.nx) * g.nx * g.ny;
          if (axis == 2) start = l;
          for (std::int64_t i = 0; i < len; ++i) line[static_cast<std::size_t>(i)] = f.data[static_cast<std::size_t>(start + i * stride[axis])];
          for (std::int64_t i = 0; i < len; ++i) {
            float acc = 0.0f;
            for (int k = -radius; k <= radius; ++k) {
              const std::int64_t j = std::clamp<std::int64_t>(i + k, 0, len - 1);
              acc += kernel[static_cast<std::size_t>(k + radius)] * line[static_cast<std::size_t>(j)];
            }
            f.data[static_cast<std::size_t>(start + i * stride[axis])] = acc;
          }
        }
      }
    }
  }
  GreyVolume out(g, 0);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, o.noise_sigma > 0.0 ? o.noise_sigma : 1.0);
  for (std::size_t i = 0; i < f.data.size(); ++i) {
    double v = f.data[i];
    if (o.noise_sigma > 0.0) v += noise(rng);
    out.data[i] = static_cast<std::uint16_t>(std::clamp(std::round(v), 0.0, 65535.0));
  }
  return out;
}

double TouchingDistance(const ShSurface& a, const ShSurface& b, const Vec3& direction) {
  const Vec3 e = direction.normalized();
  const RadiusTable ta(a), tb(b);
  const TriangleMesh sphere = MakeUnitIcosphere(4);
  std::vector<Vec3> pa, pb;
  for (const Vec3& u : sphere.vertices) {
    pa.push_back(ta.Radius(u) * u);
    pb.push_back(tb.Radius(u) * u);
  }
  auto overlap = [&](double d) {
    for (const Vec3& q : pb) {
      if (ta.Contains(q + d * e)) return true;
    }
    for (const Vec3& q : pa) {
      if (tb.Contains(q - d * e)) return true;
    }
    return false;
  };
  double lo = 0.0, hi = ta.max_radius() + tb.max_radius();
  const double tolerance = 1e-4 * std::min(ta.max_radius(), tb.max_radius());
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (overlap(mid) ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace graindem::imaging
