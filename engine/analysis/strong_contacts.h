// Strong contacts: "the top 20% of contact forces within the sample" (paper §5.2). The contacts
// are ranked by normal force and the `fraction` with the largest forces kept (ties at the
// threshold are all kept). Fabric, rose histograms and force-chain views use this subset.
#pragma once

#include <vector>

#include "engine/physics/world.h"

namespace graindem {

struct StrongContacts {
  std::vector<size_t> indices;  // into the input list, in input order
  double threshold_force = 0.0;  // smallest normal force kept [N]
};

// `fraction` in (0, 1].
StrongContacts SelectStrongContacts(const std::vector<ContactRecord>& contacts, double fraction);

}  // namespace graindem
