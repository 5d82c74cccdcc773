// Durable file writes for the server's store and configuration files: the engine's
// (engine/io/durable_file.h), under the store's names.
#pragma once

#include "engine/io/durable_file.h"

namespace graindem::store {

using graindem::DiskNearlyFull;
using graindem::ReadWholeFile;
using graindem::RenameDurably;
using graindem::SyncPath;
using graindem::WriteFileAtomically;

}  // namespace graindem::store
