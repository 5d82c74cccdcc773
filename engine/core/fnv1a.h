// FNV-1a (64 bit) over the bytes of values: a digest of bit patterns, for checks that two things
// are the same bit for bit (World::BodiesDigest, bench_trajectory_digest).
#pragma once

#include <cstddef>
#include <cstdint>

namespace graindem {

class Fnv1a {
 public:
  static constexpr std::uint64_t kOffsetBasis = 14695981039346656037ull;
  explicit Fnv1a(std::uint64_t basis = kOffsetBasis) : h_(basis) {}
  void Bytes(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) h_ = (h_ ^ p[k]) * 1099511628211ull;
  }
  // The value's bytes in memory order (little-endian on the machines this is built for).
  template <class T>
  void Add(const T& value) {
    Bytes(&value, sizeof value);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_;
};

}  // namespace graindem
