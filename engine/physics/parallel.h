// OpenMP policy shared by the engine's loops.
#pragma once

#include "engine/physics/bodies.h"

namespace graindem {

// Loops over fewer items than this run on the calling thread: below it the fork/join of a
// parallel region (~1–2 µs) costs more than the loop. Results do not depend on it.
inline constexpr Index kParallelThreshold = 1024;

}  // namespace graindem
