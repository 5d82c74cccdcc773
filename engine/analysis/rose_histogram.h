// Polar ("rose") histogram of contact normals in the shear plane (paper Fig. 11): each normal is
// projected on the x–z plane (x = shear direction, z = vertical) and its orientation
// θ = atan2(n_z, n_x) taken modulo 180° (a contact normal has no sign). Bin k covers
// [k, k+1) · 180°/bins; the full rose is the histogram drawn twice (θ and θ + 180°).
#pragma once

#include <vector>

#include "engine/geometry/vec.h"

namespace graindem {

struct RoseHistogram {
  std::vector<double> fraction;    // share of the normals in each bin (sums to 1)
  std::vector<double> mean_force;  // mean of the weights in each bin (e.g. normal force [N]), 0 if empty
  double bin_width_deg = 0.0;
};

// `weights` may be empty (then mean_force is all 0) or one per normal.
RoseHistogram ComputeRoseHistogram(const std::vector<Vec3>& normals,
                                   const std::vector<double>& weights, int bins);

}  // namespace graindem
