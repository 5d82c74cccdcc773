// Small, fast specimens shared by the scene tests (speed knobs: few spheres, a small box, fast
// consolidation walls, 0.2 of the Rayleigh time for spheres or of the contact rule's critical
// time for clumps).
#pragma once

#include "engine/scenes/specimen.h"

namespace graindem::testing {

inline SpecimenOptions SmallSpecimen(int count, double box, double height, double stress) {
  SpecimenOptions o;
  o.count = count;
  o.sizes.basis = SizeBasis::kByNumber;  // the tests' expectations are for sizes by number
  o.box_x_m = o.box_y_m = box;
  o.height_m = height;
  o.rayleigh_fraction = 0.2;
  o.contact_fraction = 0.2;
  o.consolidation.wall_speed_m_s = 0.2;
  o.consolidation.target_stress_pa = stress;
  o.consolidation.max_time_s = 0.5;
  return o;
}

}  // namespace graindem::testing
