#include "engine/scenes/sphere_bed.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/physics/plane_wall.h"

namespace graindem {

SceneDescription MakeSphereBed(const SphereBedOptions& o) {
  SceneDescription scene;
  scene.materials = {o.material};
  scene.gravity = Vec3(0.0, 0.0, -9.81);
  scene.duration = o.duration;
  scene.time_step = o.time_step;
  const double cell = 1.05 * o.diameter_max;
  const int nx = std::max(1, static_cast<int>(std::floor(o.box_x / cell)));
  const int ny = std::max(1, static_cast<int>(std::floor(o.box_y / cell)));
  const double slack_x = (o.box_x - nx * cell) / nx;
  const double slack_y = (o.box_y - ny * cell) / ny;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < o.count; ++k) {
    const int layer = k / (nx * ny);
    const int ix = k % nx, iy = (k / nx) % ny;
    SphereSpec s;
    const double d = o.diameter_min + (o.diameter_max - o.diameter_min) * unit(rng);
    s.radius = 0.5 * d;
    const double free_xy = 0.5 * (cell - d);
    s.position = Vec3((ix + 0.5) * (cell + slack_x) + free_xy * (2.0 * unit(rng) - 1.0),
                      (iy + 0.5) * (cell + slack_y) + free_xy * (2.0 * unit(rng) - 1.0),
                      (layer + 0.5) * cell);
    s.density = o.density;
    scene.spheres.push_back(s);
  }
  scene.walls = {PlaneWall("bottom", Vec3::Zero(), Vec3::UnitZ()),
                 PlaneWall("x_min", Vec3::Zero(), Vec3::UnitX()),
                 PlaneWall("x_max", Vec3(o.box_x, 0, 0), -Vec3::UnitX()),
                 PlaneWall("y_min", Vec3::Zero(), Vec3::UnitY()),
                 PlaneWall("y_max", Vec3(0, o.box_y, 0), -Vec3::UnitY())};
  scene.output.timeseries_interval = o.duration / 300.0;
  scene.output.trajectory_interval = o.duration / 10.0;
  return scene;
}

}  // namespace graindem
