#include "engine/physics/material.h"

#include <cmath>
#include <numbers>

#include "engine/core/number_text.h"

namespace graindem {

Status ValidateMaterial(const Material& m, const std::string& where) {
  if (!(m.youngs_modulus_pa > 0.0) || !std::isfinite(m.youngs_modulus_pa)) {
    return InvalidArgument(where + ".youngs_modulus_pa = " + NumberText(m.youngs_modulus_pa) +
                           " is outside the allowed range (0, inf) Pa");
  }
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5)) {
    return InvalidArgument(where + ".poisson_ratio = " + NumberText(m.poisson_ratio) +
                           " is outside the allowed range (-1, 0.5)");
  }
  if (!(m.restitution > 0.0 && m.restitution <= 1.0)) {
    return InvalidArgument(where + ".restitution = " + NumberText(m.restitution) +
                           " is outside the allowed range (0, 1]");
  }
  if (!(m.friction >= 0.0) || !std::isfinite(m.friction)) {
    return InvalidArgument(where + ".friction = " + NumberText(m.friction) +
                           " is outside the allowed range [0, inf)");
  }
  if (!(m.rolling_friction >= 0.0) || !std::isfinite(m.rolling_friction)) {
    return InvalidArgument(where + ".rolling_friction = " + NumberText(m.rolling_friction) +
                           " is outside the allowed range [0, inf)");
  }
  return Status::Ok();
}

PairCoefficients CombineMaterials(const Material& a, const Material& b) {
  PairCoefficients c;
  const double na = a.poisson_ratio, nb = b.poisson_ratio;
  const double ya = a.youngs_modulus_pa, yb = b.youngs_modulus_pa;
  c.y_eff = 1.0 / ((1.0 - na * na) / ya + (1.0 - nb * nb) / yb);
  c.g_eff = 1.0 / (2.0 * (2.0 - na) * (1.0 + na) / ya + 2.0 * (2.0 - nb) * (1.0 + nb) / yb);
  const double e = 0.5 * (a.restitution + b.restitution);
  const double log_e = std::log(e);
  c.beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
  c.sqrt_st_over_sn = std::sqrt(4.0 * c.g_eff / c.y_eff);
  c.friction = 0.5 * (a.friction + b.friction);
  c.rolling_friction = 0.5 * (a.rolling_friction + b.rolling_friction);
  return c;
}

MaterialTable::MaterialTable(std::vector<Material> materials) : materials_(std::move(materials)) {
  const size_t n = materials_.size();
  pairs_.resize(n * n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) pairs_[i * n + j] = CombineMaterials(materials_[i], materials_[j]);
  }
}

Status MaterialTable::SetPairFriction(int a, int b, double friction, double rolling_friction) {
  const std::string where = "material_pair(" + std::to_string(a) + ", " + std::to_string(b) + ")";
  if (a < 0 || a >= size() || b < 0 || b >= size()) {
    return InvalidArgument(where + ": material index outside the allowed range [0, " +
                           std::to_string(size()) + ")");
  }
  if (!(friction >= 0.0) || !std::isfinite(friction)) {
    return InvalidArgument(where + ".friction = " + NumberText(friction) +
                           " is outside the allowed range [0, inf)");
  }
  if (!std::isfinite(rolling_friction)) {
    return InvalidArgument(where + ".rolling_friction = " + NumberText(rolling_friction) +
                           " is outside the allowed range [0, inf)");
  }
  for (PairCoefficients* p : {&pairs_[static_cast<size_t>(a * size() + b)],
                              &pairs_[static_cast<size_t>(b * size() + a)]}) {
    p->friction = friction;
    if (rolling_friction >= 0.0) p->rolling_friction = rolling_friction;
  }
  return Status::Ok();
}

int MaterialTable::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i) {
    if (materials_[static_cast<size_t>(i)].name == name) return i;
  }
  return -1;
}

bool MaterialTable::any_friction() const {
  for (const auto& p : pairs_) {
    if (p.friction > 0.0) return true;
  }
  return false;
}

bool MaterialTable::any_rolling_friction() const {
  for (const auto& p : pairs_) {
    if (p.rolling_friction > 0.0) return true;
  }
  return false;
}

}  // namespace graindem
