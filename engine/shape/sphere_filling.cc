#include "engine/shape/sphere_filling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace graindem {
namespace {

struct TangentSphere {
  double radius = std::numeric_limits<double>::infinity();
  int touching = -1;
};

// Smallest r_B = |AB|² / (2 AB·n) over the other vertices (step 2).
TangentSphere GrowTangentSphere(const std::vector<Vec3>& v, int a, const Vec3& n) {
  TangentSphere best;
  const Vec3& pa = v[static_cast<size_t>(a)];
  for (int b = 0; b < static_cast<int>(v.size()); ++b) {
    if (b == a) continue;
    const Vec3 ab = v[static_cast<size_t>(b)] - pa;
    const double along = ab.dot(n);
    if (along <= 0.0) continue;  // behind the tangent plane: never touched by the growing sphere
    const double r = ab.squaredNorm() / (2.0 * along);
    if (r < best.radius) best = {r, b};
  }
  return best;
}

// Signed distance from a point to the surface of the nearest existing sphere (negative
// inside one), the quantity constraint (1) compares with d_min.
double DistanceToSpheres(const std::vector<Sphere>& spheres, const Vec3& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Sphere& s : spheres) d = std::min(d, (p - s.center).norm() - s.radius);
  return d;
}

}  // namespace

const char* FillingOrderName(FillingOrder order) {
  return order == FillingOrder::kRandom ? "random" : "largest_first";
}

StatusOr<FillingOrder> ParseFillingOrder(const std::string& name) {
  if (name == "random") return FillingOrder::kRandom;
  if (name == "largest_first" || name == "largest-first") return FillingOrder::kLargestFirst;
  return InvalidArgument("unknown filling order '" + name + "' (random or largest_first)");
}

Status ValidateSphereFillingParameters(const SphereFillingParameters& p) {
  if (!(p.d_min >= 0.0) || !std::isfinite(p.d_min)) return InvalidArgument("sphere filling: d_min must be ≥ 0");
  if (!(p.r_min >= 0.0) || !std::isfinite(p.r_min)) return InvalidArgument("sphere filling: r_min must be ≥ 0");
  if (!(p.p_max > 0.0 && p.p_max <= 1.0)) {
    return InvalidArgument("sphere filling: p_max must be in (0, 1] (a share of the vertices)");
  }
  if (p.max_spheres < 0) return InvalidArgument("sphere filling: max_spheres must be ≥ 0");
  return Status::Ok();
}

StatusOr<SphereFillingResult> FillWithSpheres(const std::vector<Vec3>& vertices,
                                              const std::vector<Vec3>& inward_normals,
                                              double equivalent_radius,
                                              const SphereFillingParameters& parameters) {
  if (Status s = ValidateSphereFillingParameters(parameters); !s.ok()) return s;
  if (vertices.size() < 4) return InvalidArgument("sphere filling: needs at least 4 surface vertices");
  if (inward_normals.size() != vertices.size()) {
    return InvalidArgument("sphere filling: one inward normal per vertex is required");
  }
  if (!(equivalent_radius > 0)) return InvalidArgument("sphere filling: equivalent radius must be positive");
  const int n = static_cast<int>(vertices.size());
  const double d_min = parameters.d_min * equivalent_radius;
  const double r_min = parameters.r_min * equivalent_radius;
  const int budget = std::max(1, static_cast<int>(std::floor(parameters.p_max * n)));
  const int max_spheres = parameters.max_spheres > 0 ? parameters.max_spheres : n;

  SphereFillingResult out;
  std::vector<bool> available(static_cast<size_t>(n), true);
  auto try_vertex = [&](int a, const TangentSphere* precomputed) {
    ++out.sampled;
    available[static_cast<size_t>(a)] = false;
    const Vec3& pa = vertices[static_cast<size_t>(a)];
    if (!out.spheres.empty() && DistanceToSpheres(out.spheres, pa) < d_min) {
      ++out.rejected_near_existing;  // constraint (1)
      return;
    }
    const Vec3& normal = inward_normals[static_cast<size_t>(a)];
    const TangentSphere t = precomputed ? *precomputed : GrowTangentSphere(vertices, a, normal);
    if (t.touching < 0) return;
    available[static_cast<size_t>(t.touching)] = false;
    if (t.radius < r_min) {
      ++out.rejected_small;  // constraint (2)
      return;
    }
    out.spheres.push_back({pa + t.radius * normal, t.radius});
  };

  if (parameters.order == FillingOrder::kRandom) {
    std::mt19937_64 random(parameters.seed);
    // Random order without replacement over the available vertices: keep a pool, swap-remove.
    std::vector<int> pool(static_cast<size_t>(n));
    std::iota(pool.begin(), pool.end(), 0);
    while (out.sampled < budget && static_cast<int>(out.spheres.size()) < max_spheres) {
      // Drop vertices that left the candidate set as touching vertices.
      int a = -1;
      while (!pool.empty()) {
        std::uniform_int_distribution<size_t> pick(0, pool.size() - 1);
        const size_t k = pick(random);
        const int candidate = pool[k];
        pool[k] = pool.back();
        pool.pop_back();
        if (available[static_cast<size_t>(candidate)]) {
          a = candidate;
          break;
        }
      }
      if (a < 0) break;  // every vertex used
      try_vertex(a, nullptr);
    }
  } else {
    std::vector<TangentSphere> tangent(static_cast<size_t>(n));
    for (int a = 0; a < n; ++a) {
      tangent[static_cast<size_t>(a)] = GrowTangentSphere(vertices, a, inward_normals[static_cast<size_t>(a)]);
    }
    std::vector<int> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    // Ties are broken by vertex index, so the order (and the clump) is reproducible.
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
      return tangent[static_cast<size_t>(x)].radius > tangent[static_cast<size_t>(y)].radius;
    });
    for (int a : order) {
      if (out.sampled >= budget || static_cast<int>(out.spheres.size()) >= max_spheres) break;
      if (!available[static_cast<size_t>(a)]) continue;
      try_vertex(a, &tangent[static_cast<size_t>(a)]);
    }
  }
  if (out.spheres.empty()) {
    return FailedPrecondition(
        "sphere filling produced no sphere: every candidate was smaller than r_min or within "
        "d_min of another; lower r_min or d_min, or raise p_max");
  }
  return out;
}

}  // namespace graindem
