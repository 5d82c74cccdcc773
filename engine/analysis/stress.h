// Stress measures of a granular specimen.
//
// Boundary stress: the force a wall receives from the particles, projected on the wall's
// inward normal and divided by the area it acts on (compression positive). This is how the
// paper's vertical stress is measured and servo-controlled (§4).
//
// Internal stress: the Love–Weber average over the particle–particle contacts in a volume V,
//   σ_ij = (1/V) Σ_c f_i^c l_j^c,
// with f^c the force on body i and l^c = x_i − x_j the branch vector between the two bodies'
// centres of mass (compression positive). Wall contacts are left out, so it measures the
// stress carried by the granular skeleton inside the box.
#pragma once

#include <vector>

#include "engine/geometry/vec.h"
#include "engine/physics/world.h"

namespace graindem {

// σ = −(F_wall · n) / area [Pa]; n is the wall's normal (into the domain).
double WallNormalStress(const World& world, Index wall, double area);
// Tangential (in-plane) force component the wall receives along `direction` [N].
double WallForceAlong(const World& world, Index wall, const Vec3& direction);

// Love–Weber stress tensor of the given particle–particle contacts over `volume` [Pa].
Mat3 ContactStressTensor(const World& world, const std::vector<ContactRecord>& contacts,
                         double volume);

}  // namespace graindem
