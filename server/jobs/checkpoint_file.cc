#include "server/jobs/checkpoint_file.h"

#include <cstring>
#include <filesystem>
#include <type_traits>
#include <vector>

#include "engine/io/durable_file.h"
#include "server/jobs/binary_codec.h"

namespace graindem::jobs {

namespace {

// 02: with job id and spec digest; 03: with the angular momentum of clump worlds (02 could not
// resume a world of clumps); 04: with the digest of the bodies the state is of.
constexpr char kMagic[8] = {'G', 'D', 'C', 'K', 'P', 'T', '0', '4'};
constexpr char kTrailer[8] = {'G', 'D', 'C', 'K', 'E', 'N', 'D', '!'};

// The field list, once, for both directions.
template <class Io, class S>
bool Fields(Io& io, S& c) {
  return io.Text(c.job_id) && io.Text(c.spec_digest) && io.Value(c.segments_committed) &&
         io.Value(c.compute_seconds) && io.Value(c.kinetic_energy_initial) &&
         WorldStateFields(io, c.state);
}

}  // namespace

std::string SerializeCheckpoint(const Checkpoint& checkpoint) {
  BinaryWriter io;
  io.Tag(kMagic);
  io.Value(BinaryLayoutGuard());
  Fields(io, checkpoint);
  io.Tag(kTrailer);
  return io.Take();
}

StatusOr<Checkpoint> ParseCheckpoint(const std::string& bytes) {
  BinaryReader in(bytes);
  Checkpoint c;
  std::uint32_t layout = 0;
  if (!in.Tag(kMagic) || !in.Value(layout) || layout != BinaryLayoutGuard()) {
    return Status(StatusCode::kDataLoss, "checkpoint: not a graindem checkpoint of this build");
  }
  if (!Fields(in, c) || !in.Tag(kTrailer) || !in.AtEnd()) {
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
