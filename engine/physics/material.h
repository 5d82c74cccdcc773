// Elastic and frictional material properties, and the per-pair effective coefficients of the
// Hertz–Mindlin law (LIGGGHTS `pair_style gran model hertz tangential history`, whose
// `fix property/global ... peratomtype(pair)` tables these mirror).
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace graindem {

struct Material {
  std::string name;
  double youngs_modulus_pa = 0.0;  // Y, > 0
  double poisson_ratio = 0.0;      // ν in (−1, 0.5)
  double restitution = 1.0;        // e in (0, 1]
  double friction = 0.0;           // sliding friction μ ≥ 0
  double rolling_friction = 0.0;   // μr ≥ 0 (CDT rolling resistance, used only when enabled)
};

// Named field and allowed range in every message, e.g. "materials[1].poisson_ratio = 0.7 is
// outside the allowed range (-1, 0.5)". `where` is the field path prefix.
Status ValidateMaterial(const Material& m, const std::string& where);

// Coefficients for one material pair, precomputed once (docs/engine.md, "Contact law").
struct PairCoefficients {
  double y_eff = 0.0;  // Y* = 1/((1-νi²)/Yi + (1-νj²)/Yj)                      [Pa]
  double g_eff = 0.0;  // G* = 1/(2(2-νi)(1+νi)/Yi + 2(2-νj)(1+νj)/Yj)           [Pa]
  double beta = 0.0;   // β = ln e / sqrt(ln² e + π²), e = restitution of the pair (≤ 0)
  double sqrt_st_over_sn = 0.0;  // √(St/Sn) = √(4G*/Y*): γt = γn √(St/Sn), one sqrt less
  double friction = 0.0;
  double rolling_friction = 0.0;
};

// The pair table. Pair restitution and friction follow LIGGGHTS' `peratomtypepair`: here taken
// as the mean of the two materials' values (identical materials give that material's value).
// A pair's friction can be overridden afterwards (SetPairFriction), e.g. frictionless walls in
// a frictional specimen, which the mean rule cannot express; without overrides the table is the
// mean rule exactly.
class MaterialTable {
 public:
  MaterialTable() = default;
  explicit MaterialTable(std::vector<Material> materials);

  int size() const { return static_cast<int>(materials_.size()); }
  const Material& material(int i) const { return materials_[static_cast<size_t>(i)]; }
  const PairCoefficients& pair(int a, int b) const {
    return pairs_[static_cast<size_t>(a * size() + b)];
  }
  // Sets μ (and, if given ≥ 0, μr) of the pair (a, b) and (b, a). INVALID_ARGUMENT naming the
  // field for an index outside [0, size) or a coefficient that is negative or not finite; the
  // table is unchanged then.
  Status SetPairFriction(int a, int b, double friction, double rolling_friction = -1.0);
  // Index of the named material, or −1.
  int find(const std::string& name) const;
  // True when any pair has μ > 0 / μr > 0 (kernel selection).
  bool any_friction() const;
  bool any_rolling_friction() const;

 private:
  std::vector<Material> materials_;
  std::vector<PairCoefficients> pairs_;
};

PairCoefficients CombineMaterials(const Material& a, const Material& b);

}  // namespace graindem
