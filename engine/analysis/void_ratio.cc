#include "engine/analysis/void_ratio.h"

namespace graindem {

double SolidVolume(const Bodies& bodies, double density) {
  double mass = 0.0;
  for (double m : bodies.mass) mass += m;
  return mass / density;
}

double VoidRatio(double total_volume, double solid_volume) {
  return total_volume / solid_volume - 1.0;
}

}  // namespace graindem
