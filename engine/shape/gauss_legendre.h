// Gauss–Legendre nodes and weights on [−1, 1]: n nodes integrate polynomials of degree
// ≤ 2n − 1 exactly.
#pragma once

#include <vector>

namespace graindem {

struct GaussLegendreRule {
  std::vector<double> nodes;    // ascending
  std::vector<double> weights;  // sum to 2
};

// Newton iteration on P_n from Chebyshev-like initial guesses; accurate to rounding for n up
// to several hundred.
GaussLegendreRule MakeGaussLegendreRule(int n);

}  // namespace graindem
