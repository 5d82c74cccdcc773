#include "engine/analysis/coordination_number.h"

#include <algorithm>
#include <utility>

namespace graindem {

CoordinationNumber ComputeCoordinationNumber(Index bodies,
                                             const std::vector<ContactRecord>& particle_contacts) {
  std::vector<std::pair<Index, Index>> pairs;
  pairs.reserve(particle_contacts.size());
  for (const ContactRecord& c : particle_contacts) {
    if (c.body_j < 0 || c.body_i == c.body_j) continue;
    pairs.emplace_back(std::min(c.body_i, c.body_j), std::max(c.body_i, c.body_j));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<int> degree(static_cast<size_t>(bodies), 0);
  for (const auto& [a, b] : pairs) {
    ++degree[static_cast<size_t>(a)];
    ++degree[static_cast<size_t>(b)];
  }
  std::int64_t n0 = 0, n1 = 0;
  for (int d : degree) {
    n0 += (d == 0);
    n1 += (d == 1);
  }
  CoordinationNumber out;
  out.contacts = static_cast<std::int64_t>(pairs.size());
  out.rattlers = n0 + n1;
  const auto c2 = static_cast<double>(2 * out.contacts);
  if (bodies > 0) out.z = c2 / static_cast<double>(bodies);
  const auto active = static_cast<double>(bodies - n0 - n1);
  if (active > 0.0) out.z_mechanical = (c2 - static_cast<double>(n1)) / active;
  return out;
}

}  // namespace graindem
