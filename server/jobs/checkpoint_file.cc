#include "server/jobs/checkpoint_file.h"

#include <cstring>
#include <filesystem>
#include <type_traits>
#include <vector>

#include "engine/io/durable_file.h"

namespace graindem::jobs {

namespace {

constexpr char kMagic[8] = {'G', 'D', 'C', 'K', 'P', 'T', '0', '2'};  // 02: with job id, digest
constexpr char kTrailer[8] = {'G', 'D', 'C', 'K', 'E', 'N', 'D', '!'};

class Writer {
 public:
  template <class T>
  void Value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    out_.append(p, sizeof(T));
  }
  template <class T>
  void Array(const std::vector<T>& v) {
    static_assert(std::is_arithmetic_v<T>);
    Value(static_cast<std::uint64_t>(v.size()));
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void Array(const std::vector<Vec3>& v) {
    std::vector<double> flat;
    flat.reserve(3 * v.size());
    for (const Vec3& x : v) flat.insert(flat.end(), {x.x(), x.y(), x.z()});
    Array(flat);
  }
  void Array(const std::vector<Quat>& v) {
    std::vector<double> flat;
    flat.reserve(4 * v.size());
    for (const Quat& q : v) flat.insert(flat.end(), {q.w(), q.x(), q.y(), q.z()});
    Array(flat);
  }
  void Text(const std::string& t) {
    Value(static_cast<std::uint64_t>(t.size()));
    out_.append(t);
  }
  void Raw(const char* p, size_t n) { out_.append(p, n); }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <class T>
  bool Value(T& v) {
    if (in_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  template <class T>
  bool Array(std::vector<T>& v) {
    static_assert(std::is_arithmetic_v<T>);
    std::uint64_t n = 0;
    if (!Value(n) || n > (in_.size() - pos_) / sizeof(T)) return false;
    v.resize(n);
    std::memcpy(v.data(), in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return true;
  }
  bool Array(std::vector<Vec3>& v) {
    std::vector<double> flat;
    if (!Array(flat) || flat.size() % 3 != 0) return false;
    v.resize(flat.size() / 3);
    for (size_t k = 0; k < v.size(); ++k) v[k] = Vec3(flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]);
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
  bool Expect(const char (&tag)[8]) {
    if (in_.size() - pos_ < 8 || std::memcmp(in_.data() + pos_, tag, 8) != 0) return false;
    pos_ += 8;
    return true;
  }
  bool AtEnd() const { return pos_ == in_.size(); }

 private:
  const std::string& in_;
  size_t pos_ = 0;
};

// The field list, once, for both directions.
template <class Io, class S>
bool Fields(Io& io, S& c) {
  auto& s = c.state;
  return io.Text(c.job_id) && io.Text(c.spec_digest) && io.Value(c.segments_committed) && io.Value(c.compute_seconds) &&
         io.Value(c.kinetic_energy_initial) && io.Value(s.time) && io.Value(s.step) &&
         io.Array(s.position) && io.Array(s.velocity) && io.Array(s.angular_velocity) &&
         io.Array(s.force) && io.Array(s.torque) && io.Array(s.orientation) &&
         io.Array(s.wall_point) && io.Array(s.wall_velocity) && io.Array(s.pair_i) &&
         io.Array(s.pair_j) && io.Array(s.pair_shear) && io.Array(s.wall_sphere) &&
         io.Array(s.wall_index) && io.Array(s.wall_shear);
}

// Writer::Value returns void; adapt it so Fields can chain with &&.
class ChainWriter {
 public:
  template <class T>
  bool Value(const T& v) {
    w.Value(v);
    return true;
  }
  template <class V>
  bool Array(const V& v) {
    w.Array(v);
    return true;
  }
  bool Text(const std::string& t) {
    w.Text(t);
    return true;
  }
  Writer w;
};

}  // namespace

std::string SerializeCheckpoint(const Checkpoint& checkpoint) {
  ChainWriter io;
  io.w.Raw(kMagic, sizeof(kMagic));
  // Layout guard: a build with different type sizes must not misread the file.
  io.Value(static_cast<std::uint32_t>(sizeof(double) * 100 + sizeof(std::int64_t) * 10 + sizeof(Index)));
  Fields(io, checkpoint);
  io.w.Raw(kTrailer, sizeof(kTrailer));
  return io.w.Take();
}

StatusOr<Checkpoint> ParseCheckpoint(const std::string& bytes) {
  Reader in(bytes);
  Checkpoint c;
  std::uint32_t layout = 0;
  const std::uint32_t expected =
      static_cast<std::uint32_t>(sizeof(double) * 100 + sizeof(std::int64_t) * 10 + sizeof(Index));
  if (!in.Expect(kMagic) || !in.Value(layout) || layout != expected) {
    return Status(StatusCode::kDataLoss, "checkpoint: not a graindem checkpoint of this build");
  }
  if (!Fields(in, c) || !in.Expect(kTrailer) || !in.AtEnd()) {
    return Status(StatusCode::kDataLoss, "checkpoint: truncated or corrupt");
  }
  return c;
}

Status WriteCheckpointFile(const std::string& path, const Checkpoint& checkpoint) {
  return WriteFileAtomically(path, SerializeCheckpoint(checkpoint));
}

StatusOr<Checkpoint> ReadCheckpointFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return NotFound("no checkpoint at '" + path + "'");
  StatusOr<std::string> bytes = ReadWholeFile(path);
  if (!bytes.ok()) return bytes.status();
  StatusOr<Checkpoint> c = ParseCheckpoint(bytes.value());
  if (!c.ok()) return Status(c.status().code(), path + ": " + c.status().message());
  return c;
}

Status ClaimWorkDir(const std::string& work_dir, const std::string& job_id,
                    const std::string& spec_digest, bool* resumable) {
  *resumable = false;
  if (work_dir.empty()) return Status::Ok();
  const std::string owner = work_dir + "/owner";
  const std::string mine = job_id + "\n" + spec_digest + "\n";
  StatusOr<std::string> there = ReadWholeFile(owner);
  if (there.ok() && there.value() == mine) {
    *resumable = true;
    return Status::Ok();
  }
  std::error_code ec;
  std::filesystem::remove_all(work_dir, ec);
  std::filesystem::create_directories(work_dir, ec);
  if (ec) return Internal("work folder '" + work_dir + "': " + ec.message());
  return WriteFileAtomically(owner, mine);
}

}  // namespace graindem::jobs
