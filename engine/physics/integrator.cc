#include "engine/physics/integrator.h"

#include <algorithm>
#include <cmath>

#include "engine/physics/parallel.h"
#include "engine/physics/rigid_rotation.h"

namespace graindem {

double InitialIntegrateSpheres(Bodies& bodies, double dt, const Vec3* reference) {
  const double half = 0.5 * dt;
  const Index n = bodies.size();
  Vec3* x = bodies.position.data();
  Vec3* v = bodies.velocity.data();
  Vec3* w = bodies.angular_velocity.data();
  const Vec3* f = bodies.force.data();
  const Vec3* t = bodies.torque.data();
  const double* inv_m = bodies.inv_mass.data();
  const Vec3* inv_i = bodies.inv_inertia.data();
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    v[b] += (half * inv_m[b]) * f[b];
    w[b] += half * inv_i[b].cwiseProduct(t[b]);
    x[b] += dt * v[b];
    worst = std::max(worst, (x[b] - reference[b]).squaredNorm());
  }
  return worst;
}

void InitialIntegrateClumps(Bodies& bodies, std::vector<Vec3>& angular_momentum, double dt) {
  const double half = 0.5 * dt;
  const Index n = bodies.size();
  Vec3* x = bodies.position.data();
  Vec3* v = bodies.velocity.data();
  Vec3* w = bodies.angular_velocity.data();
  const Vec3* f = bodies.force.data();
  const Vec3* t = bodies.torque.data();
  const double* inv_m = bodies.inv_mass.data();
  const Vec3* inv_i = bodies.inv_inertia.data();
  Quat* q = bodies.orientation.data();
  Vec3* l = angular_momentum.data();
  const Vec3* inertia = bodies.inertia.data();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    v[b] += (half * inv_m[b]) * f[b];
    l[b] += half * t[b];
    x[b] += dt * v[b];
    FreeRotation(inertia[b], l[b], dt, q[b]);
    w[b] = WorldAngularVelocity(q[b], inv_i[b], l[b]);
  }
}

bool FinalIntegrateSpheres(Bodies& bodies, double dt, double speed_limit2) {
  const double half = 0.5 * dt;
  const Index n = bodies.size();
  Vec3* v = bodies.velocity.data();
  Vec3* w = bodies.angular_velocity.data();
  const Vec3* f = bodies.force.data();
  const Vec3* t = bodies.torque.data();
  const double* inv_m = bodies.inv_mass.data();
  const Vec3* inv_i = bodies.inv_inertia.data();
  int bad = 0;
#pragma omp parallel for schedule(static) reduction(| : bad) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    v[b] += (half * inv_m[b]) * f[b];
    w[b] += half * inv_i[b].cwiseProduct(t[b]);
    // Written so that NaN fails the test.
    if (!(v[b].squaredNorm() <= speed_limit2) || !std::isfinite(w[b].squaredNorm())) bad = 1;
  }
  return bad != 0;
}

bool FinalIntegrateClumps(Bodies& bodies, std::vector<Vec3>& angular_momentum, double dt,
                          double speed_limit2) {
  const double half = 0.5 * dt;
  const Index n = bodies.size();
  Vec3* v = bodies.velocity.data();
  Vec3* w = bodies.angular_velocity.data();
  const Vec3* f = bodies.force.data();
  const Vec3* t = bodies.torque.data();
  const double* inv_m = bodies.inv_mass.data();
  const Vec3* inv_i = bodies.inv_inertia.data();
  Vec3* l = angular_momentum.data();
  const Quat* q = bodies.orientation.data();
  int bad = 0;
#pragma omp parallel for schedule(static) reduction(| : bad) if (n > kParallelThreshold)
  for (Index b = 0; b < n; ++b) {
    v[b] += (half * inv_m[b]) * f[b];
    l[b] += half * t[b];
    w[b] = WorldAngularVelocity(q[b], inv_i[b], l[b]);
    if (!(v[b].squaredNorm() <= speed_limit2) || !std::isfinite(w[b].squaredNorm())) bad = 1;
  }
  return bad != 0;
}

}  // namespace graindem
