#include "server/jobs/snapshot_to_proto.h"

#include <algorithm>
#include <vector>

#include "engine/analysis/strong_contacts.h"

namespace graindem::jobs {

v1::ForceChainSnapshot ForceChainSnapshotOf(const World& world, int max_contacts) {
  v1::ForceChainSnapshot snap;
  snap.set_step(world.step_count());
  snap.set_simulated_time_s(world.time());
  std::vector<ContactRecord> contacts = world.Contacts();
  std::erase_if(contacts, [](const ContactRecord& c) { return c.overlap <= 0.0; });
  const StrongContacts strong =
      SelectStrongContacts(contacts, kForceChainSnapshotCriterion);
  snap.set_mean_normal_force_n(strong.mean_force);
  snap.set_contact_count(static_cast<int>(contacts.size()));
  std::vector<size_t> order = strong.indices;
  // Strongest first; equal forces in contact order, so a snapshot is the same on every run.
  std::stable_sort(order.begin(), order.end(), [&contacts](size_t a, size_t b) {
    return contacts[a].normal_force > contacts[b].normal_force;
  });
  if (order.size() > static_cast<size_t>(max_contacts)) order.resize(max_contacts);
  for (size_t k : order) {
    const ContactRecord& c = contacts[k];
    v1::ContactForce* f = snap.add_strong();
    f->set_body_i(c.body_i);
    f->set_body_j(c.body_j);
    f->mutable_point_m()->set_x(c.point.x());
    f->mutable_point_m()->set_y(c.point.y());
    f->mutable_point_m()->set_z(c.point.z());
    f->set_normal_force_n(c.normal_force);
  }
  return snap;
}

}  // namespace graindem::jobs
