// A World's contacts → graindem.v1.ForceChainSnapshot, the force-chain frames WatchJob streams
// to watchers that ask for them.
#pragma once

#include "engine/physics/world.h"
#include "graindem/v1/jobs.pb.h"

namespace graindem::jobs {

// The strong contacts of `world` now, strongest first, at most `max_contacts` of them, with the
// count and mean normal force of every touching contact.
v1::ForceChainSnapshot ForceChainSnapshotOf(const World& world, int max_contacts);

}  // namespace graindem::jobs
