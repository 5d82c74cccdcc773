// A small, fast test scene as graindem.v1.Scene JSON: spheres on a grid dropped into a box
// (floor and four side walls), with deterministic sideways velocities so they collide.
#pragma once

#include <string>

namespace graindem::testing {

struct SphereDropOptions {
  int spheres = 64;
  double duration_s = 0.02;
  double timeseries_interval_s = 0.0;  // 0 → the scene default (1/1000 of the duration)
  double trajectory_interval_s = 0.005;
};

std::string SphereDropSceneJson(const SphereDropOptions& options);

}  // namespace graindem::testing
