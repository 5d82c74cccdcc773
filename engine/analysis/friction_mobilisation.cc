#include "engine/analysis/friction_mobilisation.h"

#include <algorithm>

namespace graindem {

FrictionMobilisation ComputeFrictionMobilisation(const std::vector<ContactRecord>& contacts,
                                                 const std::vector<double>& friction, int bins) {
  FrictionMobilisation out;
  const auto nb = static_cast<size_t>(std::max(1, bins));
  out.probability.assign(nb, 0.0);
  out.density.assign(nb, 0.0);
  double sum = 0.0;
  std::int64_t sliding = 0;
  for (size_t k = 0; k < contacts.size(); ++k) {
    const ContactRecord& c = contacts[k];
    const double mu = friction[k];
    if (!(mu > 0.0) || !(c.normal_force > 0.0)) continue;
    const double im = std::min(1.0, c.tangential_force.norm() / (mu * c.normal_force));
    sum += im;
    ++out.count;
    sliding += (im >= 0.999);
    const auto bin = std::min(nb - 1, static_cast<size_t>(im * static_cast<double>(nb)));
    out.probability[bin] += 1.0;
  }
  if (out.count == 0) return out;
  const auto n = static_cast<double>(out.count);
  out.mean = sum / n;
  out.sliding_fraction = static_cast<double>(sliding) / n;
  for (size_t b = 0; b < nb; ++b) {
    out.probability[b] /= n;
    out.density[b] = out.probability[b] * static_cast<double>(nb);
  }
  return out;
}

}  // namespace graindem
