#include "engine/analysis/strong_contacts.h"

#include <algorithm>
#include <functional>
#include <cmath>

namespace graindem {

StrongContacts SelectStrongContacts(const std::vector<ContactRecord>& contacts,
                                    double fraction) {
  StrongContacts out;
  if (contacts.empty()) return out;
  std::vector<double> forces;
  forces.reserve(contacts.size());
  for (const ContactRecord& c : contacts) forces.push_back(c.normal_force);
  const auto n = static_cast<double>(forces.size());
  const auto keep = static_cast<size_t>(
      std::clamp(std::ceil(fraction * n), 1.0, n));
  // The keep-th largest force is the threshold.
  std::nth_element(forces.begin(), forces.begin() + static_cast<std::ptrdiff_t>(keep - 1),
                   forces.end(), std::greater<double>());
  out.threshold_force = forces[keep - 1];
  for (size_t k = 0; k < contacts.size(); ++k) {
    if (contacts[k].normal_force >= out.threshold_force) out.indices.push_back(k);
  }
  return out;
}

}  // namespace graindem
