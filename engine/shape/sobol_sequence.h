// Three-dimensional Sobol low-discrepancy sequence (Gray-code construction, 32-bit), with
// the direction numbers of Joe & Kuo (2008) for the first three dimensions. Its star
// discrepancy falls like (log N)³/N instead of N^{−1/2}, which is why quasi-Monte Carlo mass
// properties converge faster than the paper's Monte Carlo (eqs. 4–7).
#pragma once

#include <array>
#include <cstdint>

namespace graindem {

class SobolSequence3 {
 public:
  SobolSequence3();
  // Next point in [0, 1)³. The first point is the origin.
  std::array<double, 3> Next();
  std::uint64_t index() const { return index_; }

 private:
  std::array<std::array<std::uint32_t, 32>, 3> direction_{};
  std::array<std::uint32_t, 3> state_{};
  std::uint64_t index_ = 0;
};

}  // namespace graindem
