#include "server/jobs/snapshot_to_proto.h"

#include <algorithm>
#include <vector>

namespace graindem::jobs {

v1::ForceChainSnapshot ForceChainSnapshotOf(const World& world, int max_contacts) {
  v1::ForceChainSnapshot snap;
  snap.set_step(world.step_count());
  snap.set_simulated_time_s(world.time());
  std::vector<ContactRecord> contacts = world.Contacts();
  std::erase_if(contacts, [](const ContactRecord& c) { return c.overlap <= 0.0; });
  double sum = 0.0;
  for (const ContactRecord& c : contacts) sum += c.normal_force;
  const double mean = contacts.empty() ? 0.0 : sum / static_cast<double>(contacts.size());
  snap.set_mean_normal_force_n(mean);
  snap.set_contact_count(static_cast<int>(contacts.size()));
  std::erase_if(contacts, [mean](const ContactRecord& c) { return c.normal_force <= mean; });
  std::sort(contacts.begin(), contacts.end(), [](const ContactRecord& a, const ContactRecord& b) {
    return a.normal_force > b.normal_force;
  });
  if (contacts.size() > static_cast<size_t>(max_contacts)) contacts.resize(max_contacts);
  for (const ContactRecord& c : contacts) {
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
