// A World's contacts → graindem.v1.ForceChainSnapshot, the force-chain frames WatchJob streams
// to watchers that ask for them.
#pragma once

#include "engine/analysis/strong_contacts.h"
#include "engine/physics/world.h"
#include "graindem/v1/jobs.pb.h"

namespace graindem::jobs {

// The snapshots' strong contacts: normal force above the mean of every touching contact (not
// the result files' top 20 %, engine/analysis/strong_contacts.h).
inline const StrongContactCriterion kForceChainSnapshotCriterion =
    StrongContactCriterion::AboveMeanForce();

// The strong contacts of `world` now (kForceChainSnapshotCriterion over the contacts that
// touch), strongest first, at most `max_contacts` of them, with the count and mean normal force
// of every touching contact.
v1::ForceChainSnapshot ForceChainSnapshotOf(const World& world, int max_contacts);

}  // namespace graindem::jobs
