// Strong contacts: the contacts that carry the force chains. There are two criteria, each named
// for what it keeps, and every user says which it takes:
// - TopFraction(f): "the top 20% of contact forces within the sample" (paper §5.2, f = 0.2):
//   the contacts ranked by normal force and the fraction f with the largest forces kept (ties
//   at the threshold are all kept). The direct shear test's fabric of strong contacts, its
//   `strong_contacts` counts and the rose histograms of result files use this one.
// - AboveMeanForce(): the contacts whose normal force is above the mean normal force of all
//   (Radjai's "strong network"). The force-chain snapshots WatchJob streams use this one.
#pragma once

#include <string>
#include <vector>

#include "engine/physics/world.h"

namespace graindem {

struct StrongContactCriterion {
  enum class Kind { kTopFraction, kAboveMeanForce };
  Kind kind = Kind::kTopFraction;
  double fraction = 0.2;  // kTopFraction: in (0, 1]

  static StrongContactCriterion TopFraction(double fraction) {
    return {Kind::kTopFraction, fraction};
  }
  static StrongContactCriterion AboveMeanForce() { return {Kind::kAboveMeanForce, 0.0}; }
  // "top 20 % by normal force", "normal force above the mean".
  std::string Describe() const;
};

struct StrongContacts {
  std::vector<size_t> indices;  // into the input list, in input order
  // kTopFraction: the smallest normal force kept; kAboveMeanForce: the mean, which a kept
  // contact exceeds [N].
  double threshold_force = 0.0;
  double mean_force = 0.0;  // mean normal force of every input contact [N]; 0 for none
};

StrongContacts SelectStrongContacts(const std::vector<ContactRecord>& contacts,
                                    const StrongContactCriterion& criterion);

}  // namespace graindem
