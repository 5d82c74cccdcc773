#include "engine/scenes/template_shape_source.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graindem {

TemplateShape ToTemplateShape(const ShapeTemplate& t) {
  return TemplateShape{t.name, t.spheres, t.particle.volume, t.particle_frame.moments};
}

StatusOr<TemplateShapeSource> TemplateShapeSource::Create(
    const std::vector<TemplateShape>& templates, std::string library_name) {
  if (templates.empty()) {
    return InvalidArgument("specimen.template_names: the template set '" + library_name +
                           "' is empty");
  }
  TemplateShapeSource source;
  source.library_name_ = std::move(library_name);
  for (const TemplateShape& t : templates) {
    const double v = t.volume_m3;
    if (t.members.empty() || !(v > 0.0) || !(t.principal_moments_m5.minCoeff() > 0.0)) {
      return InvalidArgument("specimen.template_names: template '" + t.name +
                             "' needs member spheres, a volume > 0 and principal moments > 0");
    }
    const double s = 1.0 / std::cbrt(6.0 * v / std::numbers::pi);  // 1 / d_eq
    UnitClump c;
    c.name = t.name;
    c.volume = v * s * s * s;
    c.principal_moments = t.principal_moments_m5 * std::pow(s, 5);
    for (const Sphere& m : t.members) {
      c.members.push_back(Sphere{m.center * s, m.radius * s});
      c.bounding_radius = std::max(c.bounding_radius, (m.center.norm() + m.radius) * s);
    }
    source.clumps_.push_back(std::move(c));
  }
  return source;
}

ParticleShape TemplateShapeSource::Make(double d, std::mt19937_64& rng) const {
  std::uniform_int_distribution<size_t> pick(0, clumps_.size() - 1);
  const UnitClump& c = clumps_[pick(rng)];
  ParticleShape p;
  p.name = c.name;
  for (const Sphere& m : c.members) p.members.push_back(Sphere{m.center * d, m.radius * d});
  p.volume_m3 = c.volume * d * d * d;
  p.principal_moments_per_density = c.principal_moments * std::pow(d, 5);
  p.bounding_radius_m = c.bounding_radius * d;
  return p;
}

}  // namespace graindem
