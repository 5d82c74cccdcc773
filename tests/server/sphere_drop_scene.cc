#include "tests/server/sphere_drop_scene.h"

#include <cmath>
#include <cstdio>

namespace graindem::testing {

std::string SphereDropSceneJson(const SphereDropOptions& o) {
  const double r = 1e-3;  // [m]
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(o.spheres))));
  const double spacing = 2.5 * r;
  const double half_box = 0.5 * side * spacing + r;
  std::string bodies;
  char buf[512];
  for (int n = 0; n < o.spheres; ++n) {
    const int i = n % side, j = (n / side) % side, k = n / (side * side);
    const double x = (i - 0.5 * (side - 1)) * spacing, y = (j - 0.5 * (side - 1)) * spacing;
    const double z = 1.5 * r + k * spacing;
    // Sideways speeds from a fixed pattern: collisions without any random generator.
    const double vx = 0.05 * std::sin(1.3 * n), vy = 0.05 * std::cos(0.7 * n);
    std::snprintf(buf, sizeof(buf),
                  "%s{\"position_m\": {\"x\": %.17g, \"y\": %.17g, \"z\": %.17g}, "
                  "\"velocity_m_s\": {\"x\": %.17g, \"y\": %.17g, \"z\": -0.1}, "
                  "\"radius_m\": %.17g, \"density_kg_m3\": 2600}",
                  n == 0 ? "" : ",\n    ", x, y, z, vx, vy, r * (1.0 - 0.1 * (n % 3) / 2.0));
    bodies += buf;
  }
  std::string walls;
  const char* names[] = {"floor", "x_min", "x_max", "y_min", "y_max"};
  const double points[5][3] = {{0, 0, 0}, {-half_box, 0, 0}, {half_box, 0, 0}, {0, -half_box, 0},
                               {0, half_box, 0}};
  const double normals[5][3] = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  for (int w = 0; w < 5; ++w) {
    std::snprintf(buf, sizeof(buf),
                  "%s{\"name\": \"%s\", \"plane\": {\"point_m\": {\"x\": %.17g, \"y\": %.17g, "
                  "\"z\": %.17g}, \"normal\": {\"x\": %g, \"y\": %g, \"z\": %g}}}",
                  w == 0 ? "" : ",\n    ", names[w], points[w][0], points[w][1], points[w][2],
                  normals[w][0], normals[w][1], normals[w][2]);
    walls += buf;
  }
  std::snprintf(buf, sizeof(buf),
                "\"duration_s\": %.17g,\n  \"output\": {\"timeseries_interval_s\": %.17g, "
                "\"trajectory_interval_s\": %.17g}",
                o.duration_s, o.timeseries_interval_s, o.trajectory_interval_s);
  return "{\n  \"materials\": [{\"name\": \"sand\", \"youngs_modulus_pa\": 5e7, "
         "\"poisson_ratio\": 0.25, \"restitution\": 0.5, \"friction\": 0.5}],\n  \"bodies\": [\n    " +
         bodies + "\n  ],\n  \"walls\": [\n    " + walls +
         "\n  ],\n  \"gravity_m_s2\": {\"z\": -9.81},\n  " + buf + "\n}\n";
}

}  // namespace graindem::testing
