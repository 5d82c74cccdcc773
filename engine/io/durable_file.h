// Making a finished file durable: every result file is written under a temporary name and
// moved into place only when complete; these make that move survive a power cut (fsync of the
// file, rename, fsync of the folder). A full disk (ENOSPC, EDQUOT) is RESOURCE_EXHAUSTED, any
// other failure INTERNAL, each naming the path.
#pragma once

#include <string>

#include "engine/core/status.h"

namespace graindem {

// fsync of a file or folder by path.
Status SyncPath(const std::string& path);
// Syncs `from`, renames it to `to` (same folder) and syncs the folder.
Status RenameDurably(const std::string& from, const std::string& to);
// The status of a failed system call on `what`, from errno.
Status FileError(const std::string& what);

}  // namespace graindem
