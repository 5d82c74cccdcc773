// Durable file writes: the data goes to a temporary file next to the target, is flushed to the
// disk (fsync), renamed over the target, and the folder is synced too, so after a crash the
// target holds either the old or the new content, never a mix.
#pragma once

#include <string>

#include "engine/core/status.h"

namespace graindem::store {

Status WriteFileAtomically(const std::string& path, const std::string& content);
// Renames `from` to `to` and syncs the file and the folder (both in the same folder).
Status RenameDurably(const std::string& from, const std::string& to);
// fsync of a file or folder by path.
Status SyncPath(const std::string& path);
StatusOr<std::string> ReadWholeFile(const std::string& path);

}  // namespace graindem::store
