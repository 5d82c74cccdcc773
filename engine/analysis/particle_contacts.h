// The contacts the paper's micro analysis is about (§5.2): those between two different
// particles, as opposed to particle–wall contacts. A clump pair touching through several
// member spheres gives one record per member contact (each carries its own force).
#pragma once

#include <vector>

#include "engine/physics/world.h"

namespace graindem {

// Particle–particle contacts with a compressive (positive) normal force. Contacts whose
// damped normal force is momentarily tensile carry no load in the sense of the paper's force
// chains and are left out.
std::vector<ContactRecord> ParticleContacts(const std::vector<ContactRecord>& all);

// Sliding friction μ of each contact's material pair (for I_m = |f_t|/(μ f_n)).
std::vector<double> ContactFriction(const World& world, const std::vector<ContactRecord>& contacts);

}  // namespace graindem
