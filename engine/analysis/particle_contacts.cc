#include "engine/analysis/particle_contacts.h"

namespace graindem {

std::vector<ContactRecord> ParticleContacts(const std::vector<ContactRecord>& all) {
  std::vector<ContactRecord> out;
  out.reserve(all.size());
  for (const ContactRecord& c : all) {
    if (c.body_j < 0 || c.body_i == c.body_j) continue;
    if (!(c.normal_force > 0.0)) continue;
    out.push_back(c);
  }
  return out;
}

std::vector<double> ContactFriction(const World& world,
                                    const std::vector<ContactRecord>& contacts) {
  std::vector<double> mu;
  mu.reserve(contacts.size());
  const auto& material = world.members().material;
  for (const ContactRecord& c : contacts) {
    const Index mi = material[static_cast<size_t>(c.i)];
    const Index mj = c.j >= 0 ? material[static_cast<size_t>(c.j)]
                              : world.walls()[static_cast<size_t>(-1 - c.j)].material;
    mu.push_back(world.materials().pair(mi, mj).friction);
  }
  return mu;
}

}  // namespace graindem
