// Specimen particles from a template library (paper §4: clumps "randomly selected from the
// template library" with random orientations). Each particle draws one template uniformly and
// scales it so that its volume-equivalent diameter is the drawn size. The dynamics use the
// template's particle volume and principal moments (of the real particle, not of its spheres):
// the paper gives each clump "the real mass and inertia" of its particle.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/scenes/specimen.h"
#include "engine/shape/shape_template.h"

namespace graindem {

// A template as a specimen needs it, at any size (scaled on use).
struct TemplateShape {
  std::string name;
  std::vector<Sphere> members;            // principal body frame, origin at the centre of mass [m]
  double volume_m3 = 0.0;                 // of the particle
  Vec3 principal_moments_m5 = Vec3::Zero();  // per unit density, of the particle [m⁵]
};

// What a specimen needs of a shape template (engine/shape/shape_template.h): its member spheres
// and the particle's exact volume and principal moments.
TemplateShape ToTemplateShape(const ShapeTemplate& t);

class TemplateShapeSource final : public ShapeSource {
 public:
  // Fails (INVALID_ARGUMENT naming the template) when `templates` is empty or a template has
  // no member spheres, no volume or a non-positive moment.
  static StatusOr<TemplateShapeSource> Create(const std::vector<TemplateShape>& templates,
                                              std::string library_name);

  std::string name() const override { return "templates:" + library_name_; }
  ParticleShape Make(double equivalent_diameter_m, std::mt19937_64& rng) const override;

 private:
  struct UnitClump {  // scaled to d_eq = 1
    std::string name;
    std::vector<Sphere> members;
    double volume = 0.0;
    Vec3 principal_moments = Vec3::Zero();
    double bounding_radius = 0.0;
  };
  std::vector<UnitClump> clumps_;
  std::string library_name_;
};

}  // namespace graindem
