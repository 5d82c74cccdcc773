// The binary layout of the job checkpoints (checkpoint_file.h, lab_checkpoint_file.h): values
// in the host's layout, arrays and texts after their length, read back with every length
// checked against what is left. One field list per struct serves both directions: a function
// template over the codec (BinaryWriter or BinaryReader) that chains its fields with &&.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/geometry/vec.h"
#include "engine/physics/world_state.h"

namespace graindem::jobs {

class BinaryWriter {
 public:
  static constexpr bool kReading = false;
  template <class T>
  bool Value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
    return true;
  }
  bool Value(const Vec3& v) { return Value(v.x()) && Value(v.y()) && Value(v.z()); }
  bool Value(const Mat3& m) {
    for (int k = 0; k < 9; ++k) Value(m(k / 3, k % 3));
    return true;
  }
  template <class T>
  bool Array(const std::vector<T>& v) {
    static_assert(std::is_arithmetic_v<T>);
    Value(static_cast<std::uint64_t>(v.size()));
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    return true;
  }
  bool Array(const std::vector<Vec3>& v) {
    std::vector<double> flat;
    flat.reserve(3 * v.size());
    for (const Vec3& x : v) flat.insert(flat.end(), {x.x(), x.y(), x.z()});
    return Array(flat);
  }
  bool Array(const std::vector<Quat>& v) {
    std::vector<double> flat;
    flat.reserve(4 * v.size());
    for (const Quat& q : v) flat.insert(flat.end(), {q.w(), q.x(), q.y(), q.z()});
    return Array(flat);
  }
  bool Text(const std::string& t) {
    Value(static_cast<std::uint64_t>(t.size()));
    out_.append(t);
    return true;
  }
  bool Tag(const char (&tag)[8]) {
    out_.append(tag, 8);
    return true;
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

class BinaryReader {
 public:
  static constexpr bool kReading = true;
  explicit BinaryReader(const std::string& in) : in_(in) {}
  template <class T>
  bool Value(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (in_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool Value(Vec3& v) { return Value(v.x()) && Value(v.y()) && Value(v.z()); }
  bool Value(Mat3& m) {
    for (int k = 0; k < 9; ++k) {
      if (!Value(m(k / 3, k % 3))) return false;
    }
    return true;
  }
  template <class T>
  bool Array(std::vector<T>& v) {
    static_assert(std::is_arithmetic_v<T>);
    std::uint64_t n = 0;
    if (!Value(n) || n > (in_.size() - pos_) / sizeof(T)) return false;
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return true;
  }
  bool Array(std::vector<Vec3>& v) {
    std::vector<double> flat;
    if (!Array(flat) || flat.size() % 3 != 0) return false;
    v.resize(flat.size() / 3);
    for (size_t k = 0; k < v.size(); ++k)
      v[k] = Vec3(flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]);
    return true;
  }
  bool Array(std::vector<Quat>& v) {
    std::vector<double> flat;
    if (!Array(flat) || flat.size() % 4 != 0) return false;
    v.resize(flat.size() / 4);
    for (size_t k = 0; k < v.size(); ++k) {
      v[k] = Quat(flat[4 * k], flat[4 * k + 1], flat[4 * k + 2], flat[4 * k + 3]);
    }
    return true;
  }
  bool Text(std::string& t) {
    std::uint64_t n = 0;
    if (!Value(n) || n > in_.size() - pos_ || n > 4096) return false;
    t.assign(in_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  bool Tag(const char (&tag)[8]) {
    if (in_.size() - pos_ < 8 || std::memcmp(in_.data() + pos_, tag, 8) != 0) return false;
    pos_ += 8;
    return true;
  }
  size_t Remaining() const { return in_.size() - pos_; }
  bool AtEnd() const { return pos_ == in_.size(); }

 private:
  const std::string& in_;
  size_t pos_ = 0;
};

// A vector of structs: its length, then `each` of its elements (a reader makes room first;
// every element takes at least one byte, so a length beyond what is left is refused).
template <class Io, class V, class F>
bool List(Io& io, V& v, F each) {
  std::uint64_t n = v.size();
  if (!io.Value(n)) return false;
  if constexpr (Io::kReading) {
    if (n > io.Remaining()) return false;
    v.resize(n);
  }
  for (auto& e : v) {
    if (!each(e)) return false;
  }
  return true;
}

// The World's state (bit-exact continuation), angular momentum included (clump worlds).
template <class Io, class S>
bool WorldStateFields(Io& io, S& s) {
  return io.Value(s.bodies_digest) && io.Value(s.time) && io.Value(s.step) && io.Array(s.position) && io.Array(s.velocity) &&
         io.Array(s.angular_velocity) && io.Array(s.force) && io.Array(s.torque) &&
         io.Array(s.orientation) && io.Array(s.angular_momentum) && io.Array(s.wall_point) &&
         io.Array(s.wall_velocity) && io.Array(s.pair_i) && io.Array(s.pair_j) &&
         io.Array(s.pair_shear) && io.Array(s.wall_sphere) && io.Array(s.wall_index) &&
         io.Array(s.wall_shear);
}

// Guards a file against a build whose types differ in size.
inline std::uint32_t BinaryLayoutGuard() {
  return static_cast<std::uint32_t>(sizeof(double) * 100 + sizeof(std::int64_t) * 10 +
                                    sizeof(Index));
}

}  // namespace graindem::jobs
