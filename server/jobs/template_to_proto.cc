#include "server/jobs/template_to_proto.h"

#include <algorithm>
#include <cctype>
#include <numbers>

namespace graindem::jobs {

std::string TemplateIdOf(const std::string& name) {
  std::string id;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    id += std::isalnum(u) != 0 ? static_cast<char>(std::tolower(u)) : '-';
  }
  return id;
}

v1::ShapeTemplate PlainSphereTemplateProto() {
  const double d = 1e-3, r = 0.5 * d;
  const double volume = std::numbers::pi * d * d * d / 6.0;
  const double moment = 0.4 * volume * r * r;  // per unit density [m⁵]
  v1::ShapeTemplate t;
  t.set_name("templates/sphere");
  t.set_kind(v1::TEMPLATE_KIND_SPHERE);
  t.set_source("built-in plain sphere, 1 mm diameter");
  t.set_library("builtin");
  t.set_sphere_count(1);
  t.set_volume_m3(volume);
  t.set_equivalent_diameter_m(d);
  t.set_surface_area_m2(std::numbers::pi * d * d);
  t.set_sphericity(1.0);
  t.set_elongation(1.0);
  t.set_flatness(1.0);
  t.set_convexity(1.0);
  t.set_principal_moment_1_m5(moment);
  t.set_principal_moment_2_m5(moment);
  t.set_principal_moment_3_m5(moment);
  v1::MemberSphere* s = t.add_spheres();
  s->set_radius_m(r);
  return t;
}

v1::ShapeTemplate TemplateToProto(const ShapeTemplate& e, const std::string& library) {
  v1::ShapeTemplate t;
  t.set_name("templates/" + TemplateIdOf(e.name));
  t.set_kind(v1::TEMPLATE_KIND_CLUMP);
  t.set_source(e.source);
  t.set_library(library);
  t.set_sphere_count(static_cast<int>(e.spheres.size()));
  const ShapeDescriptors& d = e.descriptors;
  t.set_volume_m3(d.volume);
  t.set_equivalent_diameter_m(d.equivalent_diameter);
  t.set_surface_area_m2(d.surface_area);
  t.set_sphericity(d.sphericity);
  t.set_elongation(d.elongation);
  t.set_flatness(d.flatness);
  t.set_convexity(d.convexity);
  t.set_principal_moment_1_m5(e.particle_frame.moments[0]);
  t.set_principal_moment_2_m5(e.particle_frame.moments[1]);
  t.set_principal_moment_3_m5(e.particle_frame.moments[2]);
  t.set_clump_volume_deviation(e.accuracy.volume_deviation);
  t.set_clump_mean_moment_deviation(e.accuracy.mean_moment_deviation);
  t.set_filling_method(FillingMethodName(e.method));
  t.set_fidelity_measured(e.fidelity.measured);
  if (e.fidelity.measured) {
    t.set_clump_iou(e.fidelity.iou);
    t.set_surface_distance_grain_to_clump_r_eq(e.fidelity.grain_to_clump);
    t.set_surface_distance_clump_to_grain_r_eq(e.fidelity.clump_to_grain);
  }
  double smallest = e.spheres.empty() ? 0.0 : e.spheres.front().radius;
  for (const Sphere& s : e.spheres) smallest = std::min(smallest, s.radius);
  t.set_smallest_member_radius_m(smallest);
  t.set_build_seconds(e.build_seconds);
  for (const Sphere& s : e.spheres) {
    v1::MemberSphere* m = t.add_spheres();
    m->set_x_m(s.center.x());
    m->set_y_m(s.center.y());
    m->set_z_m(s.center.z());
    m->set_radius_m(s.radius);
  }
  return t;
}

}  // namespace graindem::jobs
