#include "engine/analysis/strong_contacts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace graindem {

std::string StrongContactCriterion::Describe() const {
  if (kind == Kind::kAboveMeanForce) return "normal force above the mean";
  char b[64];
  std::snprintf(b, sizeof b, "top %g %% by normal force", 100.0 * fraction);
  return b;
}

StrongContacts SelectStrongContacts(const std::vector<ContactRecord>& contacts,
                                    const StrongContactCriterion& criterion) {
  StrongContacts out;
  if (contacts.empty()) return out;
  const auto n = static_cast<double>(contacts.size());
  double sum = 0.0;
  for (const ContactRecord& c : contacts) sum += c.normal_force;
  out.mean_force = sum / n;
  if (criterion.kind == StrongContactCriterion::Kind::kAboveMeanForce) {
    out.threshold_force = out.mean_force;
    for (size_t k = 0; k < contacts.size(); ++k) {
      if (contacts[k].normal_force > out.threshold_force) out.indices.push_back(k);
    }
    return out;
  }
  std::vector<double> forces;
  forces.reserve(contacts.size());
  for (const ContactRecord& c : contacts) forces.push_back(c.normal_force);
  const auto keep = static_cast<size_t>(std::clamp(std::ceil(criterion.fraction * n), 1.0, n));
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
