#include "engine/shape/optimized_filling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>
#include <random>
#include <utility>

#include "engine/core/number_text.h"
#include "engine/geometry/aabb.h"
#include "engine/geometry/mass_properties.h"
#include "engine/geometry/mesh_mass_properties.h"
#include "engine/shape/sobol_sequence.h"

namespace graindem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A member must account for at least this share of the grain's voxels, when it is placed
// (greedy gain) and after the optimisation (pruning).
constexpr double kSmallestShare = 1e-3;

// The voxelised solid: occupancy t ∈ [0, 1] per voxel and the signed distance D at the voxel
// centres (> 0 inside).
struct Grid {
  Vec3 origin = Vec3::Zero();  // lower corner of voxel (0, 0, 0)
  double h = 0.0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<double> t;
  std::vector<double> distance;
  double target_voxels = 0.0;  // Σ t

  size_t Index(int i, int j, int k) const {
    return (static_cast<size_t>(k) * static_cast<size_t>(ny) + static_cast<size_t>(j)) *
               static_cast<size_t>(nx) +
           static_cast<size_t>(i);
  }
  size_t size() const {
    return static_cast<size_t>(nx) * static_cast<size_t>(ny) * static_cast<size_t>(nz);
  }
  Vec3 Center(int i, int j, int k) const { return origin + h * Vec3(i + 0.5, j + 0.5, k + 0.5); }
  // Trilinear signed distance; clamped to the grid.
  double Distance(const Vec3& p) const {
    const Vec3 u = (p - origin) / h - Vec3::Constant(0.5);
    std::array<int, 3> lo{};
    std::array<double, 3> f{};
    const std::array<int, 3> n{nx, ny, nz};
    for (int d = 0; d < 3; ++d) {
      const double c = std::clamp(u[d], 0.0, static_cast<double>(n[static_cast<size_t>(d)] - 1));
      lo[static_cast<size_t>(d)] =
          std::min(static_cast<int>(std::floor(c)), n[static_cast<size_t>(d)] - 2);
      f[static_cast<size_t>(d)] = c - lo[static_cast<size_t>(d)];
    }
    double out = 0.0;
    for (int c = 0; c < 8; ++c) {
      const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
      const double w = (di ? f[0] : 1 - f[0]) * (dj ? f[1] : 1 - f[1]) * (dk ? f[2] : 1 - f[2]);
      out += w * distance[Index(lo[0] + di, lo[1] + dj, lo[2] + dk)];
    }
    return out;
  }
  Vec3 DistanceGradient(const Vec3& p) const {
    Vec3 g;
    for (int d = 0; d < 3; ++d) {
      Vec3 e = Vec3::Zero();
      e[d] = 0.5 * h;
      g[d] = (Distance(p + e) - Distance(p - e)) / h;
    }
    return g;
  }
  // Index range of the voxel centres within `radius` of `c` along each axis.
  void Range(const Vec3& c, double radius, std::array<int, 3>* lo, std::array<int, 3>* hi) const {
    const std::array<int, 3> n{nx, ny, nz};
    for (int d = 0; d < 3; ++d) {
      const double a = (c[d] - radius - origin[d]) / h - 0.5;
      const double b = (c[d] + radius - origin[d]) / h - 0.5;
      (*lo)[static_cast<size_t>(d)] = std::max(0, static_cast<int>(std::ceil(a)));
      (*hi)[static_cast<size_t>(d)] =
          std::min(n[static_cast<size_t>(d)] - 1, static_cast<int>(std::floor(b)));
    }
  }
};

// Exact 1-D squared distance transform of f (Felzenszwalb & Huttenlocher 2012), in place.
void DistanceTransform1D(std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                         std::vector<double>& z, int n) {
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    if (f[static_cast<size_t>(q)] == kInf) continue;
    if (f[static_cast<size_t>(v[static_cast<size_t>(k)])] == kInf) {
      v[static_cast<size_t>(k)] = q;
      continue;
    }
    double s = 0;
    while (true) {
      const int p = v[static_cast<size_t>(k)];
      s = ((f[static_cast<size_t>(q)] + q * q) - (f[static_cast<size_t>(p)] + p * p)) /
          (2.0 * (q - p));
      if (s <= z[static_cast<size_t>(k)] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    ++k;
    v[static_cast<size_t>(k)] = q;
    z[static_cast<size_t>(k)] = s;
    z[static_cast<size_t>(k) + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<size_t>(k) + 1] < q) ++k;
    const int p = v[static_cast<size_t>(k)];
    const double fp = f[static_cast<size_t>(p)];
    d[static_cast<size_t>(q)] = fp == kInf ? kInf : (q - p) * (q - p) + fp;
  }
  for (int q = 0; q < n; ++q) f[static_cast<size_t>(q)] = d[static_cast<size_t>(q)];
}

// Squared distance (in voxels²) from every voxel to the nearest voxel where `seed` is true.
std::vector<double> SquaredDistanceTo(const Grid& g, const std::vector<bool>& seed) {
  std::vector<double> out(g.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = seed[i] ? 0.0 : kInf;
  const int n_max = std::max({g.nx, g.ny, g.nz});
  std::vector<double> f(static_cast<size_t>(n_max)), d(static_cast<size_t>(n_max)),
      z(static_cast<size_t>(n_max) + 1);
  std::vector<int> v(static_cast<size_t>(n_max));
  auto pass = [&](int n, auto index_of, int count_a, int count_b) {
    for (int a = 0; a < count_a; ++a) {
      for (int b = 0; b < count_b; ++b) {
        for (int q = 0; q < n; ++q) f[static_cast<size_t>(q)] = out[index_of(q, a, b)];
        DistanceTransform1D(f, d, v, z, n);
        for (int q = 0; q < n; ++q) out[index_of(q, a, b)] = f[static_cast<size_t>(q)];
      }
    }
  };
  pass(
      g.nx, [&](int q, int a, int b) { return g.Index(q, a, b); }, g.ny, g.nz);
  pass(
      g.ny, [&](int q, int a, int b) { return g.Index(a, q, b); }, g.nx, g.nz);
  pass(
      g.nz, [&](int q, int a, int b) { return g.Index(a, b, q); }, g.nx, g.ny);
  return out;
}

// Entry (+1) and exit (−1) heights of a vertical ray through (x, y).
struct Crossing {
  double z;
  int sign;
};

bool RayCrossing(const Vec3& a, const Vec3& b, const Vec3& c, double x, double y, Crossing* out) {
  // Barycentric coordinates in the xy projection.
  const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
  if (det == 0.0) return false;  // vertical triangle: the ray grazes it
  const double l1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
  const double l2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
  const double l0 = 1.0 - l1 - l2;
  if (l0 < 0.0 || l1 < 0.0 || l2 < 0.0) return false;
  out->z = l0 * a.z() + l1 * b.z() + l2 * c.z();
  out->sign = det > 0.0 ? -1 : +1;  // outward normal with +z component: the ray leaves
  return true;
}

// Inside intervals of the ray through (x, y); false when the crossings do not pair up (the ray
// met an edge or a vertex exactly).
bool RayIntervals(std::vector<Crossing>& crossings,
                  std::vector<std::pair<double, double>>* intervals) {
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& p, const Crossing& q) {
    return p.z < q.z || (p.z == q.z && p.sign > q.sign);
  });
  intervals->clear();
  int winding = 0;
  double start = 0.0;
  for (const Crossing& c : crossings) {
    const int before = winding;
    winding += c.sign;
    if (before <= 0 && winding > 0) start = c.z;
    if (before > 0 && winding <= 0) intervals->push_back({start, c.z});
  }
  return winding == 0;
}

Grid Voxelise(const TriangleMesh& mesh, double h, double pad, const Vec3& jitter) {
  Aabb box;
  for (const Vec3& v : mesh.vertices) box.Extend(v);
  Grid g;
  g.h = h;
  g.origin = box.lower - Vec3::Constant(pad) - jitter * h;
  const Vec3 size = box.upper + Vec3::Constant(pad) - g.origin;
  g.nx = static_cast<int>(std::ceil(size.x() / h)) + 1;
  g.ny = static_cast<int>(std::ceil(size.y() / h)) + 1;
  g.nz = static_cast<int>(std::ceil(size.z() / h)) + 1;
  g.t.assign(g.size(), 0.0);
  // 2 × 2 rays per voxel column, at ±h/4.
  const int sx = 2 * g.nx, sy = 2 * g.ny;
  std::vector<std::vector<Crossing>> rays(static_cast<size_t>(sx) * static_cast<size_t>(sy));
  auto ray_x = [&](int i) { return g.origin.x() + (i + 0.5) * 0.5 * h; };
  auto ray_y = [&](int j) { return g.origin.y() + (j + 0.5) * 0.5 * h; };
  for (const auto& tri : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<size_t>(tri[0])];
    const Vec3& b = mesh.vertices[static_cast<size_t>(tri[1])];
    const Vec3& c = mesh.vertices[static_cast<size_t>(tri[2])];
    const double x0 = std::min({a.x(), b.x(), c.x()}), x1 = std::max({a.x(), b.x(), c.x()});
    const double y0 = std::min({a.y(), b.y(), c.y()}), y1 = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, static_cast<int>(std::ceil((x0 - g.origin.x()) / (0.5 * h) - 0.5)));
    const int i1 =
        std::min(sx - 1, static_cast<int>(std::floor((x1 - g.origin.x()) / (0.5 * h) - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((y0 - g.origin.y()) / (0.5 * h) - 0.5)));
    const int j1 =
        std::min(sy - 1, static_cast<int>(std::floor((y1 - g.origin.y()) / (0.5 * h) - 0.5)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        Crossing cross{};
        if (RayCrossing(a, b, c, ray_x(i), ray_y(j), &cross)) {
          rays[static_cast<size_t>(j) * static_cast<size_t>(sx) + static_cast<size_t>(i)].push_back(
              cross);
        }
      }
    }
  }
  std::vector<std::pair<double, double>> intervals;
  for (int j = 0; j < sy; ++j) {
    for (int i = 0; i < sx; ++i) {
      std::vector<Crossing>& cr =
          rays[static_cast<size_t>(j) * static_cast<size_t>(sx) + static_cast<size_t>(i)];
      if (cr.empty()) continue;
      if (!RayIntervals(cr, &intervals)) {
        // An exact edge or vertex hit: cast a slightly moved ray instead.
        const double x = ray_x(i) + 1e-7 * h, y = ray_y(j) + 1.3e-7 * h;
        cr.clear();
        for (const auto& tri : mesh.triangles) {
          Crossing cross{};
          if (RayCrossing(mesh.vertices[static_cast<size_t>(tri[0])],
                          mesh.vertices[static_cast<size_t>(tri[1])],
                          mesh.vertices[static_cast<size_t>(tri[2])], x, y, &cross)) {
            cr.push_back(cross);
          }
        }
        if (!RayIntervals(cr, &intervals)) intervals.clear();
      }
      for (const auto& [z0, z1] : intervals) {
        const int k0 = std::max(0, static_cast<int>(std::floor((z0 - g.origin.z()) / h)));
        const int k1 = std::min(g.nz - 1, static_cast<int>(std::floor((z1 - g.origin.z()) / h)));
        for (int k = k0; k <= k1; ++k) {
          const double lo = g.origin.z() + k * h, hi = lo + h;
          const double overlap = std::max(0.0, std::min(hi, z1) - std::max(lo, z0));
          g.t[g.Index(i / 2, j / 2, k)] += 0.25 * overlap / h;
        }
      }
    }
  }
  std::vector<bool> inside(g.size()), outside(g.size());
  for (size_t v = 0; v < g.size(); ++v) {
    g.t[v] = std::min(1.0, g.t[v]);
    g.target_voxels += g.t[v];
    inside[v] = g.t[v] >= 0.5;
    outside[v] = !inside[v];
  }
  const std::vector<double> to_outside = SquaredDistanceTo(g, outside);
  const std::vector<double> to_inside = SquaredDistanceTo(g, inside);
  g.distance.resize(g.size());
  for (size_t v = 0; v < g.size(); ++v) {
    g.distance[v] =
        inside[v] ? h * (std::sqrt(to_outside[v]) - 0.5) : -h * (std::sqrt(to_inside[v]) - 0.5);
  }
  return g;
}

struct Candidate {
  Vec3 center;
  double radius;
};

// Ridges of D: inside voxels where D climbs with slope < 0.8 towards every neighbour.
std::vector<Candidate> MedialCandidates(const Grid& g, double r_min) {
  std::vector<Candidate> out;
  for (int k = 1; k + 1 < g.nz; ++k) {
    for (int j = 1; j + 1 < g.ny; ++j) {
      for (int i = 1; i + 1 < g.nx; ++i) {
        const double d = g.distance[g.Index(i, j, k)];
        if (d < r_min || d <= 0.0) continue;
        bool ridge = true;
        for (int dk = -1; dk <= 1 && ridge; ++dk) {
          for (int dj = -1; dj <= 1 && ridge; ++dj) {
            for (int di = -1; di <= 1 && ridge; ++di) {
              if (!di && !dj && !dk) continue;
              const double step = g.h * std::sqrt(static_cast<double>(di * di + dj * dj + dk * dk));
              if (g.distance[g.Index(i + di, j + dj, k + dk)] - d >= 0.8 * step) ridge = false;
            }
          }
        }
        if (ridge) out.push_back({g.Center(i, j, k), d});
      }
    }
  }
  return out;
}

class Filler {
 public:
  Filler(const Grid& grid, const TriangleMesh& mesh, double r_eq,
         const OptimizedFillingParameters& p)
      : g_(grid),
        p_(p),
        r_min_(p.r_min * r_eq),
        tol_(p.protrusion * r_eq),
        eps_(0.4 * grid.h),
        band_(5.0 * eps_) {
    covered_.assign(g_.size(), false);
    depth_.assign(g_.size(), -kInf);
    second_.assign(g_.size(), -kInf);
    owner_.assign(g_.size(), -1);
    const MassProperties exact = MeshMassProperties(mesh);
    target_volume_ = exact.volume;
    const PrincipalFrame frame = ComputePrincipalFrame(exact.inertia);
    target_moments_ = frame.moments;
    target_axes_ = frame.axes;
    target_centroid_ = exact.centroid;
    Aabb box;
    for (const Vec3& v : mesh.vertices) box.Extend(v);
    sample_box_ = box;
    sample_box_.lower -= Vec3::Constant(tol_ + g_.h);
    sample_box_.upper += Vec3::Constant(tol_ + g_.h);
    SobolSequence3 sobol;
    samples_.reserve(1 << 15);
    for (int s = 0; s < (1 << 15); ++s) {
      const auto u = sobol.Next();
      samples_.push_back(sample_box_.lower +
                         Vec3(u[0], u[1], u[2]).cwiseProduct(sample_box_.size()));
    }
  }

  std::vector<Candidate> candidates;
  std::vector<Sphere> spheres;

  // Adds members from the candidates, largest symmetric-difference gain first; returns how many.
  int Greedy(int goal) {
    RecomputeCovered();
    const double min_gain = kSmallestShare * g_.target_voxels;
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry> queue;
    for (int c = 0; c < static_cast<int>(candidates.size()); ++c)
      queue.push({Gain(candidates[static_cast<size_t>(c)]), -c});
    int added = 0;
    while (static_cast<int>(spheres.size()) < goal && !queue.empty()) {
      const auto [bound, neg] = queue.top();
      queue.pop();
      if (bound < min_gain) break;
      const Candidate& c = candidates[static_cast<size_t>(-neg)];
      const double gain = Gain(c);
      if (!queue.empty() && gain < queue.top().first) {
        queue.push({gain, neg});
        continue;
      }
      if (gain < min_gain) break;
      spheres.push_back({c.center, std::max(c.radius, r_min_)});
      Cover(spheres.back());
      ++added;
    }
    return added;
  }

  // E = Σ (φ − t)² and, when `grad` is given, its gradient (∂/∂c, ∂/∂r per member).
  double Evaluate(std::vector<std::array<double, 4>>* grad, bool track_second) {
    std::fill(depth_.begin(), depth_.end(), -kInf);
    std::fill(owner_.begin(), owner_.end(), -1);
    if (track_second) std::fill(second_.begin(), second_.end(), -kInf);
    for (int s = 0; s < static_cast<int>(spheres.size()); ++s) {
      const Sphere& sp = spheres[static_cast<size_t>(s)];
      const double reach = sp.radius + band_;
      std::array<int, 3> lo{}, hi{};
      g_.Range(sp.center, reach, &lo, &hi);
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const double dz = g_.origin.z() + (k + 0.5) * g_.h - sp.center.z();
        for (int j = lo[1]; j <= hi[1]; ++j) {
          const double dy = g_.origin.y() + (j + 0.5) * g_.h - sp.center.y();
          const double rest = reach * reach - dy * dy - dz * dz;
          if (rest < 0.0) continue;
          // Only the voxels of this row within the reach of the sphere.
          const double half = std::sqrt(rest);
          const int i0 = std::max(
              lo[0],
              static_cast<int>(std::ceil((sp.center.x() - half - g_.origin.x()) / g_.h - 0.5)));
          const int i1 = std::min(
              hi[0],
              static_cast<int>(std::floor((sp.center.x() + half - g_.origin.x()) / g_.h - 0.5)));
          const double yz = dy * dy + dz * dz;
          for (int i = i0; i <= i1; ++i) {
            const size_t v = g_.Index(i, j, k);
            // Deep inside another member already: saturated, no gradient, nothing to track.
            if (!track_second && depth_[v] > band_) continue;
            const double dx = g_.origin.x() + (i + 0.5) * g_.h - sp.center.x();
            const double d = sp.radius - std::sqrt(dx * dx + yz);
            if (d > depth_[v]) {
              if (track_second) second_[v] = depth_[v];
              depth_[v] = d;
              owner_[v] = s;
            } else if (track_second && d > second_[v]) {
              second_[v] = d;
            }
          }
        }
      }
    }
    if (grad) grad->assign(spheres.size(), {0, 0, 0, 0});
    if (track_second) removal_.assign(spheres.size(), 0.0);
    double e = 0.0;
    for (int k = 0; k < g_.nz; ++k) {
      for (int j = 0; j < g_.ny; ++j) {
        for (int i = 0; i < g_.nx; ++i) {
          const size_t v = g_.Index(i, j, k);
          const double t = g_.t[v];
          const double d = depth_[v];
          const double phi = Occupancy(d);
          e += (phi - t) * (phi - t);
          const int o = owner_[v];
          if (o < 0) continue;
          if (track_second) {
            const double phi2 = Occupancy(second_[v]);
            removal_[static_cast<size_t>(o)] += (phi2 - t) * (phi2 - t) - (phi - t) * (phi - t);
          }
          if (grad && std::abs(d) < band_) {
            const Sphere& sp = spheres[static_cast<size_t>(o)];
            const Vec3 x = g_.Center(i, j, k) - sp.center;
            const double dist = x.norm();
            const double w = 2.0 * (phi - t) * phi * (1.0 - phi) / eps_;
            auto& gr = (*grad)[static_cast<size_t>(o)];
            gr[3] += w;
            if (dist > 0) {
              // d = r − |x − c|: ∂d/∂c = (x − c)/|x − c|.
              gr[0] += w * x.x() / dist;
              gr[1] += w * x.y() / dist;
              gr[2] += w * x.z() / dist;
            }
          }
        }
      }
    }
    return e;
  }

  void Optimise(int iterations) {
    const size_t n = spheres.size();
    std::vector<std::array<double, 4>> m(n, {0, 0, 0, 0}), s(n, {0, 0, 0, 0}), grad;
    const double beta1 = 0.9, beta2 = 0.999;
    for (int it = 0; it < iterations; ++it) {
      Evaluate(&grad, false);
      const double progress = static_cast<double>(it) / std::max(1, iterations - 1);
      const double lr = g_.h * (0.05 + 0.45 * 0.5 * (1.0 + std::cos(3.141592653589793 * progress)));
      const double c1 = 1.0 - std::pow(beta1, it + 1), c2 = 1.0 - std::pow(beta2, it + 1);
      for (size_t i = 0; i < n; ++i) {
        // A member held at its protrusion bound r = D(c) + protrusion that wants to grow can
        // only grow by moving its centre inwards: the radius follows the centre there, so
        // its gradient goes to the centre through ∇D (else centres drift to the surface and
        // the bound shrinks them).
        const bool held = grad[i][3] < 0.0 &&
                          spheres[i].radius >= g_.Distance(spheres[i].center) + tol_ - 1e-9 * g_.h;
        if (held) {
          const Vec3 dd = g_.DistanceGradient(spheres[i].center);
          for (int q = 0; q < 3; ++q) grad[i][static_cast<size_t>(q)] += grad[i][3] * dd[q];
          grad[i][3] = 0.0;
        }
        std::array<double, 4> step{};
        for (int q = 0; q < 4; ++q) {
          const double gq = grad[i][static_cast<size_t>(q)];
          m[i][static_cast<size_t>(q)] = beta1 * m[i][static_cast<size_t>(q)] + (1 - beta1) * gq;
          s[i][static_cast<size_t>(q)] =
              beta2 * s[i][static_cast<size_t>(q)] + (1 - beta2) * gq * gq;
          const double mh = m[i][static_cast<size_t>(q)] / c1,
                       sh = s[i][static_cast<size_t>(q)] / c2;
          step[static_cast<size_t>(q)] = lr * mh / (std::sqrt(sh) + 1e-12);
        }
        spheres[i].center -= Vec3(step[0], step[1], step[2]);
        spheres[i].radius =
            held ? g_.Distance(spheres[i].center) + tol_ : spheres[i].radius - step[3];
        Constrain(&spheres[i]);
      }
    }
  }

  // Drops members that do not matter (removal raises E by < 10⁻³ of the target's voxels),
  // the least useful first, one at a time; returns how many.
  int Prune() {
    int removed = 0;
    while (spheres.size() > 1) {
      Evaluate(nullptr, true);
      size_t worst = 0;
      for (size_t i = 1; i < spheres.size(); ++i) {
        if (removal_[i] < removal_[worst]) worst = i;
      }
      if (removal_[worst] >= kSmallestShare * g_.target_voxels) break;
      spheres.erase(spheres.begin() + static_cast<std::ptrdiff_t>(worst));
      ++removed;
    }
    return removed;
  }

  struct Deviation {
    double volume = 0.0;   // signed
    double moments = 0.0;  // mean |δI|
    Vec3 moment = Vec3::Zero();
    double score() const { return std::abs(volume) + moments; }
  };

  // Volume and principal moments of the union (hard, on a fixed Sobol point set) against the
  // mesh's exact ones.
  Deviation Measure(const std::vector<Sphere>& members) const {
    VolumeMoments vm;
    const double cell = sample_box_.volume() / static_cast<double>(samples_.size());
    std::int64_t n = 0;
    Vec3 first = Vec3::Zero();
    Mat3 second = Mat3::Zero();
    for (const Vec3& p : samples_) {
      bool in = false;
      for (const Sphere& s : members) {
        if ((p - s.center).squaredNorm() <= s.radius * s.radius) {
          in = true;
          break;
        }
      }
      if (!in) continue;
      ++n;
      const Vec3 d = p - target_centroid_;
      first += d;
      second.noalias() += d * d.transpose();
    }
    vm.volume = cell * static_cast<double>(n);
    vm.first = cell * (first + static_cast<double>(n) * target_centroid_);
    vm.second = cell * (second + first * target_centroid_.transpose() +
                        target_centroid_ * first.transpose() +
                        static_cast<double>(n) * target_centroid_ * target_centroid_.transpose());
    Deviation out;
    if (n == 0) {
      out.volume = -1.0;
      out.moments = 1.0;
      out.moment = Vec3::Constant(-1.0);
      return out;
    }
    const MassProperties mp = MassPropertiesFromMoments(vm);
    const Vec3 moments = ComputePrincipalFrame(mp.inertia).moments;
    out.volume = mp.volume / target_volume_ - 1.0;
    for (int k = 0; k < 3; ++k) {
      out.moment[k] = moments[k] / target_moments_[k] - 1.0;
      out.moments += std::abs(out.moment[k]) / 3.0;
    }
    return out;
  }

  // Radius scale s and stretches a_k along the target's principal axes (about its centroid),
  // by damped Newton steps on (δV, δI_1, δI_2, δI_3); kept only where it lowers |δV| + mean |δI|.
  std::vector<Sphere> Polish(const std::vector<Sphere>& members, Deviation* dev) const {
    auto apply = [&](const std::array<double, 4>& q) {
      std::vector<Sphere> out = members;
      const Mat3 stretch =
          target_axes_ * Vec3(q[1], q[2], q[3]).asDiagonal() * target_axes_.transpose();
      for (Sphere& s : out) {
        s.center = target_centroid_ + stretch * (s.center - target_centroid_);
        s.radius *= q[0];
        Constrain(&s);
      }
      return out;
    };
    auto residual = [](const Deviation& d) {
      return std::array<double, 4>{d.volume, d.moment[0], d.moment[1], d.moment[2]};
    };
    std::array<double, 4> q{1, 1, 1, 1};
    Deviation best = Measure(members);
    std::vector<Sphere> best_members = members;
    Deviation current = best;
    for (int iter = 0; iter < 4; ++iter) {
      const std::array<double, 4> f = residual(current);
      Eigen::Matrix4d jac;
      const double delta = 0.02;
      for (int c = 0; c < 4; ++c) {
        std::array<double, 4> qp = q;
        qp[static_cast<size_t>(c)] += delta;
        const std::array<double, 4> fp = residual(Measure(apply(qp)));
        for (int r = 0; r < 4; ++r)
          jac(r, c) = (fp[static_cast<size_t>(r)] - f[static_cast<size_t>(r)]) / delta;
      }
      const Eigen::Vector4d rhs(-f[0], -f[1], -f[2], -f[3]);
      Eigen::Vector4d step = jac.colPivHouseholderQr().solve(rhs);
      if (!step.allFinite()) break;
      const double largest = step.cwiseAbs().maxCoeff();
      if (largest > 0.05) step *= 0.05 / largest;
      for (int c = 0; c < 4; ++c)
        q[static_cast<size_t>(c)] = std::clamp(q[static_cast<size_t>(c)] + step[c], 0.85, 1.15);
      std::vector<Sphere> trial = apply(q);
      current = Measure(trial);
      if (current.score() < best.score()) {
        best = current;
        best_members = std::move(trial);
      }
    }
    *dev = best;
    return best_members;
  }

  double VoxelIou(const std::vector<Sphere>& members) const {
    double both = 0.0, either = 0.0;
    for (int k = 0; k < g_.nz; ++k) {
      for (int j = 0; j < g_.ny; ++j) {
        for (int i = 0; i < g_.nx; ++i) {
          const Vec3 x = g_.Center(i, j, k);
          bool in = false;
          for (const Sphere& s : members) {
            if ((x - s.center).squaredNorm() <= s.radius * s.radius) {
              in = true;
              break;
            }
          }
          const double t = g_.t[g_.Index(i, j, k)];
          both += in ? t : 0.0;
          either += in ? 1.0 : t;
        }
      }
    }
    return either > 0 ? both / either : 0.0;
  }

 private:
  double Occupancy(double d) const {
    if (d == -kInf || d < -band_) return 0.0;
    if (d > band_) return 1.0;
    return 1.0 / (1.0 + std::exp(-d / eps_));
  }

  void Constrain(Sphere* s) const {
    double room = g_.Distance(s->center) + tol_;
    if (room < r_min_) {
      // The centre drifted too close to (or beyond) the surface: move it back inwards.
      const Vec3 grad = g_.DistanceGradient(s->center);
      if (grad.norm() > 0) s->center += (r_min_ - room) * grad.normalized();
      room = std::max(r_min_, g_.Distance(s->center) + tol_);
    }
    s->radius = std::clamp(s->radius, r_min_, room);
  }

  double Gain(const Candidate& c) const {
    std::array<int, 3> lo{}, hi{};
    g_.Range(c.center, c.radius, &lo, &hi);
    const double r2 = c.radius * c.radius;
    double gain = 0.0;
    for (int k = lo[2]; k <= hi[2]; ++k) {
      for (int j = lo[1]; j <= hi[1]; ++j) {
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const size_t v = g_.Index(i, j, k);
          if (covered_[v]) continue;
          if ((g_.Center(i, j, k) - c.center).squaredNorm() <= r2) gain += 2.0 * g_.t[v] - 1.0;
        }
      }
    }
    return gain;
  }

  void Cover(const Sphere& s) {
    std::array<int, 3> lo{}, hi{};
    g_.Range(s.center, s.radius, &lo, &hi);
    for (int k = lo[2]; k <= hi[2]; ++k) {
      for (int j = lo[1]; j <= hi[1]; ++j) {
        for (int i = lo[0]; i <= hi[0]; ++i) {
          if ((g_.Center(i, j, k) - s.center).squaredNorm() <= s.radius * s.radius)
            covered_[g_.Index(i, j, k)] = true;
        }
      }
    }
  }

  void RecomputeCovered() {
    std::fill(covered_.begin(), covered_.end(), false);
    for (const Sphere& s : spheres) Cover(s);
  }

  const Grid& g_;
  const OptimizedFillingParameters& p_;
  double r_min_, tol_, eps_, band_;
  std::vector<bool> covered_;
  std::vector<double> depth_, second_, removal_;
  std::vector<int> owner_;
  double target_volume_ = 0.0;
  Vec3 target_moments_ = Vec3::Zero();
  Mat3 target_axes_ = Mat3::Identity();
  Vec3 target_centroid_ = Vec3::Zero();
  Aabb sample_box_;
  std::vector<Vec3> samples_;
};

}  // namespace

const char* FillingMethodName(FillingMethod method) {
  return method == FillingMethod::kOptimized ? "optimized" : "paper";
}

StatusOr<FillingMethod> ParseFillingMethod(const std::string& name) {
  if (name == "optimized") return FillingMethod::kOptimized;
  if (name == "paper") return FillingMethod::kPaper;
  return InvalidArgument("unknown filling method '" + name + "' (optimized or paper)");
}

Status ValidateOptimizedFillingParameters(const OptimizedFillingParameters& p) {
  if (p.max_spheres < 1 || p.max_spheres > 1000) {
    return InvalidArgument("optimized filling: max_spheres = " + std::to_string(p.max_spheres) +
                           " is outside the allowed range [1, 1000]");
  }
  if (!(p.r_min > 0.0 && p.r_min < 1.0)) {
    return InvalidArgument("optimized filling: r_min = " + NumberText(p.r_min) +
                           " (smallest member radius, × r_eq) is outside the allowed range (0, 1)");
  }
  if (!(p.protrusion >= 0.0 && p.protrusion <= 0.5)) {
    return InvalidArgument("optimized filling: protrusion = " + NumberText(p.protrusion) +
                           " (× r_eq) is outside the allowed range [0, 0.5]");
  }
  if (!(p.target_volume_deviation >= 0.0 && p.target_volume_deviation < 1.0)) {
    return InvalidArgument(
        "optimized filling: target_volume_deviation = " + NumberText(p.target_volume_deviation) +
        " is outside the allowed range [0, 1) (0: no target)");
  }
  if (!(p.target_moment_deviation >= 0.0 && p.target_moment_deviation < 1.0)) {
    return InvalidArgument(
        "optimized filling: target_moment_deviation = " + NumberText(p.target_moment_deviation) +
        " is outside the allowed range [0, 1) (0: no target)");
  }
  if (p.voxels_per_radius < 6 || p.voxels_per_radius > 40) {
    return InvalidArgument(
        "optimized filling: voxels_per_radius = " + std::to_string(p.voxels_per_radius) +
        " is outside the allowed range [6, 40]");
  }
  if (p.iterations < 0 || p.iterations > 5000) {
    return InvalidArgument("optimized filling: iterations = " + std::to_string(p.iterations) +
                           " is outside the allowed range [0, 5000]");
  }
  return Status::Ok();
}

StatusOr<OptimizedFillingResult> FillOptimized(const TriangleMesh& mesh, double equivalent_radius,
                                               const OptimizedFillingParameters& p) {
  if (Status s = ValidateOptimizedFillingParameters(p); !s.ok()) return s;
  if (!(equivalent_radius > 0) || !std::isfinite(equivalent_radius)) {
    return InvalidArgument("optimized filling: the equivalent radius must be positive, got " +
                           NumberText(equivalent_radius));
  }
  if (mesh.vertices.size() < 4 || mesh.triangles.size() < 4) {
    return InvalidArgument(
        "optimized filling: the surface mesh needs at least 4 vertices and 4 triangles");
  }
  if (const std::string defect = DescribeWatertightnessDefect(mesh); !defect.empty()) {
    return InvalidArgument("optimized filling: the surface mesh does not bound a volume: " +
                           defect);
  }
  const double h = equivalent_radius / p.voxels_per_radius;
  std::mt19937_64 random(p.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vec3 jitter(unit(random), unit(random), unit(random));
  const Grid grid = Voxelise(mesh, h, p.protrusion * equivalent_radius + 3.0 * h, jitter);
  if (grid.target_voxels < 1.0) {
    return FailedPrecondition(
        "optimized filling: the solid is smaller than a voxel (h = " + NumberText(h) + " m)");
  }

  Filler filler(grid, mesh, equivalent_radius, p);
  filler.candidates = MedialCandidates(grid, p.r_min * equivalent_radius);
  if (filler.candidates.empty()) {
    return FailedPrecondition("optimized filling: no inscribed sphere of radius ≥ r_min = " +
                              NumberText(p.r_min) + " × r_eq fits in the solid; lower r_min");
  }
  OptimizedFillingResult out;
  out.candidates = static_cast<int>(filler.candidates.size());
  out.voxels = static_cast<int>(grid.size());
  const bool has_target = p.target_volume_deviation > 0.0 || p.target_moment_deviation > 0.0;
  auto met = [&](const Filler::Deviation& d) {
    return (p.target_volume_deviation <= 0.0 || std::abs(d.volume) <= p.target_volume_deviation) &&
           (p.target_moment_deviation <= 0.0 || d.moments <= p.target_moment_deviation);
  };
  Filler::Deviation dev;
  std::vector<Sphere> result;
  if (has_target) {
    int goal = 1;
    while (true) {
      ++out.stages;
      const int added = filler.Greedy(goal);
      const bool last = goal >= p.max_spheres;
      filler.Optimise(last ? p.iterations : std::max(1, p.iterations / 2));
      filler.Prune();
      result = filler.Polish(filler.spheres, &dev);
      if (met(dev) || last || (added == 0 && out.stages > 1)) break;
      goal = std::min(p.max_spheres, std::max(goal + 1, static_cast<int>(std::ceil(1.25 * goal))));
    }
  } else {
    filler.Greedy(p.max_spheres);
    ++out.stages;
    filler.Optimise(p.iterations);
    // Members the optimisation made redundant free their budget for one more greedy round.
    if (filler.Prune() > 0 && filler.Greedy(p.max_spheres) > 0) {
      ++out.stages;
      filler.Optimise(std::max(1, p.iterations / 2));
    }
    filler.Prune();
    result = filler.Polish(filler.spheres, &dev);
  }
  out.spheres = std::move(result);
  out.voxel_volume_deviation = dev.volume;
  out.voxel_moment_deviation = dev.moments;
  out.voxel_iou = filler.VoxelIou(out.spheres);
  return out;
}

}  // namespace graindem
