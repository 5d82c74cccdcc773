// Friction mobilisation index of a contact, I_m = |f_t| / (μ f_n) (paper §5.2, after [41]):
// 1 for a sliding contact, 0 for one carrying no tangential force. In the Hertz–Mindlin law
// the Coulomb limit caps the elastic tangential force; the viscous part added to a sticking
// contact can lift |f_t| slightly above μ f_n, so I_m is clamped to 1 (it is a measure of how
// much of the sliding resistance is used).
#pragma once

#include <vector>

#include "engine/physics/world.h"

namespace graindem {

struct FrictionMobilisation {
  double mean = 0.0;
  std::int64_t count = 0;            // contacts with μ > 0 and f_n > 0
  double sliding_fraction = 0.0;     // share with I_m ≥ 0.999
  std::vector<double> probability;   // share of the contacts in each of `bins` equal bins of
                                     // [0, 1]; I_m = 1 falls in the last bin
  std::vector<double> density;       // probability / bin width (a probability density)
};

// `friction` holds μ per contact (ContactFriction); contacts with μ = 0 or f_n ≤ 0 are skipped.
FrictionMobilisation ComputeFrictionMobilisation(const std::vector<ContactRecord>& contacts,
                                                 const std::vector<double>& friction, int bins);

}  // namespace graindem
