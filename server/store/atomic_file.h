// Durable file writes: the data goes to a temporary file next to the target, is flushed to the
// disk (fsync), renamed over the target, and the folder is synced too, so after a crash the
// target holds either the old or the new content, never a mix.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/status.h"
#include "engine/io/durable_file.h"

namespace graindem::store {

// A full disk is RESOURCE_EXHAUSTED (engine/io/durable_file.h), nothing is left half-written.
Status WriteFileAtomically(const std::string& path, const std::string& content);
// The engine's durable rename and fsync (engine/io/durable_file.h), used by every writer.
using graindem::RenameDurably;
using graindem::SyncPath;
StatusOr<std::string> ReadWholeFile(const std::string& path);
// True when the file system holding `path` (or its nearest existing parent) has less than
// `min_free_bytes` available: a failed write there is taken for a full disk.
bool DiskNearlyFull(const std::string& path, std::uint64_t min_free_bytes = 1 << 20);

}  // namespace graindem::store
