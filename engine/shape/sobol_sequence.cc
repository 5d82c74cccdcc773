#include "engine/shape/sobol_sequence.h"

#include <bit>

namespace graindem {

SobolSequence3::SobolSequence3() {
  // Dimension 1: van der Corput in base 2.
  for (int k = 0; k < 32; ++k) direction_[0][k] = 1u << (31 - k);
  // Dimensions 2 and 3: primitive polynomials of degree s with coefficients a and initial
  // m values (Joe & Kuo, new-joe-kuo-6.21201: d=2: s=1 a=0 m=1; d=3: s=2 a=1 m=1,3).
  struct Poly {
    int s;
    std::uint32_t a;
    std::array<std::uint32_t, 2> m;
  };
  const Poly polys[2] = {{1, 0, {1, 0}}, {2, 1, {1, 3}}};
  for (int d = 0; d < 2; ++d) {
    const Poly& p = polys[d];
    std::array<std::uint32_t, 32> m{};
    for (int k = 0; k < p.s; ++k) m[k] = p.m[k];
    for (int k = p.s; k < 32; ++k) {
      // m_k = 2 a_1 m_{k−1} ⊕ 2² a_2 m_{k−2} ⊕ … ⊕ 2^s m_{k−s} ⊕ m_{k−s}
      std::uint32_t value = m[k - p.s] ^ (m[k - p.s] << p.s);
      for (int j = 1; j < p.s; ++j) {
        if ((p.a >> (p.s - 1 - j)) & 1u) value ^= m[k - j] << j;
      }
      m[k] = value;
    }
    for (int k = 0; k < 32; ++k) direction_[d + 1][k] = m[k] << (31 - k);
  }
}

std::array<double, 3> SobolSequence3::Next() {
  std::array<double, 3> out;
  for (int d = 0; d < 3; ++d) out[d] = static_cast<double>(state_[d]) * 0x1p-32;
  // Gray code: the next point differs in the direction number of the lowest zero bit.
  const int bit = std::countr_one(static_cast<std::uint32_t>(index_));
  for (int d = 0; d < 3; ++d) state_[d] ^= direction_[d][bit & 31];
  ++index_;
  return out;
}

}  // namespace graindem
