// A bed of spheres settling under gravity in an open box: the built-in demo scene and the
// benchmark scene (the paper's sphere sample: 6500 spheres, 1–2 mm, in a 25 × 25 mm box).
#pragma once

#include <cstdint>

#include "engine/scenes/scene.h"

namespace graindem {

struct SphereBedOptions {
  int count = 500;
  double diameter_min = 1e-3;  // [m]; diameters uniform by number in [min, max]
  double diameter_max = 2e-3;
  double box_x = 12e-3;  // [m]
  double box_y = 12e-3;
  double density = 2600.0;  // [kg/m³]
  Material material{"paper_sand", 5e7, 0.15, 0.3, 0.4, 0.0};  // Table 2 of the paper
  double duration = 0.3;    // [s]
  double time_step = 0.0;   // [s]; 0 → default fraction of the Rayleigh time
  std::uint64_t seed = 1;
};

// Spheres start on a jittered cubic lattice (cell edge 1.05 d_max) filling the box from the
// bottom up, at rest; walls: bottom plane and four side planes, same material.
SceneDescription MakeSphereBed(const SphereBedOptions& options);

}  // namespace graindem
