// Making a finished file durable: every result file is written under a temporary name and
// moved into place only when complete; these make that move survive a power cut (fsync of the
// file, rename, fsync of the folder). A full disk (ENOSPC, EDQUOT) is RESOURCE_EXHAUSTED, any
// other failure INTERNAL, each naming the path.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/status.h"

namespace graindem {

// fsync of a file or folder by path.
Status SyncPath(const std::string& path);
// Syncs `from`, renames it to `to` (same folder) and syncs the folder.
Status RenameDurably(const std::string& from, const std::string& to);
// The status of a failed system call on `what`, from errno.
Status FileError(const std::string& what);

// Writes a small file whole: to `path + ".tmp"`, fsync, rename, fsync of the folder, so after a
// crash `path` holds the old or the new content, never a mix. A full disk is
// RESOURCE_EXHAUSTED; nothing is left half-written.
Status WriteFileAtomically(const std::string& path, const std::string& content);
// A file's bytes; NOT_FOUND when it cannot be opened.
StatusOr<std::string> ReadWholeFile(const std::string& path);
// True when the file system holding `path` (or its nearest existing parent) has less than
// `min_free_bytes` available: a failed write there is taken for a full disk.
bool DiskNearlyFull(const std::string& path, std::uint64_t min_free_bytes = 1 << 20);

}  // namespace graindem
