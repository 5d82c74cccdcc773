// A checkpointed job writes its result file in segments: each checkpoint commits the current
// segment (a complete graindem.run file holding the records since the previous checkpoint) and
// starts the next one, so a crash loses only the records after the last checkpoint — exactly
// the part the resumed run recomputes. At the end the segments are joined into one file with
// the layout of docs/hdf5-layout.md: the first segment is the base, the time series,
// trajectory and contact rows of the others are appended, contact frame offsets are shifted,
// and the run attributes (steps, simulated time, wall time, neighbour rebuilds) describe the
// whole run.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace graindem::jobs {

// Writes `output + ".tmp"`, syncs it and renames it to `output`. Segments are left in place.
Status MergeResultSegments(const std::vector<std::string>& segments, const std::string& output);

}  // namespace graindem::jobs
