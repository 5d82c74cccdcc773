#include "engine/physics/time_step.h"

#include <cstdio>
#include <limits>

namespace graindem {

TimeStepChoice ChooseTimeStep(const std::vector<RayleighSphere>& spheres,
                              const TimeStepRequest& request) {
  TimeStepChoice c;
  c.rayleigh_time = std::numeric_limits<double>::infinity();
  for (const RayleighSphere& s : spheres) {
    const double t_r = RayleighTime(s.radius, s.density, s.youngs_modulus, s.poisson_ratio);
    if (t_r < c.rayleigh_time) {
      c.rayleigh_time = t_r;
      c.limiting_body = s.body;
      c.limiting_member = s.member;
      c.limiting_radius = s.radius;
    }
  }
  if (!std::isfinite(c.rayleigh_time)) {
    // No spheres: nothing constrains the step.
    c.given = request.time_step > 0.0;
    c.time_step = c.given ? request.time_step : request.fallback_step;
    c.fraction = 0.0;
    return c;
  }
  if (request.time_step > 0.0) {
    c.given = true;
    c.time_step = request.time_step;
    c.fraction = c.time_step / c.rayleigh_time;
    return c;
  }
  c.fraction =
      request.rayleigh_fraction > 0.0 ? request.rayleigh_fraction : kDefaultRayleighFraction;
  c.time_step = c.fraction * c.rayleigh_time;
  return c;
}

std::string TimeStepChoice::Describe() const {
  char buf[256];
  if (limiting_member < 0) {
    std::snprintf(buf, sizeof buf, "%.4g s %s (no spheres: no Rayleigh limit)", time_step,
                  given ? "given" : "from the duration");
    return buf;
  }
  std::snprintf(buf, sizeof buf,
                "%.4g s = %.4g t_R (%s); t_R = %.4g s of member sphere %d (body %d, r = %.4g m), "
                "the smallest Rayleigh time",
                time_step, fraction, given ? "given" : "Rayleigh rule", rayleigh_time,
                static_cast<int>(limiting_member), static_cast<int>(limiting_body),
                limiting_radius);
  return buf;
}

std::vector<RayleighSphere> RayleighSpheresOf(const Bodies& bodies, const MemberSpheres& members,
                                              const MaterialTable& materials, double density) {
  std::vector<RayleighSphere> out;
  out.reserve(static_cast<size_t>(members.size()));
  for (Index m = 0; m < members.size(); ++m) {
    const Index b = members.body[m];
    const Material& mat = materials.material(members.material[m]);
    RayleighSphere s;
    s.radius = members.radius[m];
    s.density = density > 0.0 ? density : bodies.mass[b] / bodies.volume[b];
    s.youngs_modulus = mat.youngs_modulus_pa;
    s.poisson_ratio = mat.poisson_ratio;
    s.body = b;
    s.member = m;
    out.push_back(s);
  }
  return out;
}

}  // namespace graindem
