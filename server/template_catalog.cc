#include "server/template_catalog.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

#include "engine/io/template_library.h"

namespace graindem::server {

namespace {

// Template ids follow the job id rule: [a-z0-9-], so names are safe in paths and URLs.
std::string TemplateId(const std::string& name) {
  std::string id;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    id += std::isalnum(u) != 0 ? static_cast<char>(std::tolower(u)) : '-';
  }
  return id;
}

v1::ShapeTemplate PlainSphere() {
  // A sphere of 1 mm diameter; specimen jobs scale templates to their size distribution.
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

v1::ShapeTemplate FromEngine(const ShapeTemplate& e, const std::string& library) {
  v1::ShapeTemplate t;
  t.set_name("templates/" + TemplateId(e.name));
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
  for (const Sphere& s : e.spheres) {
    v1::MemberSphere* m = t.add_spheres();
    m->set_x_m(s.center.x());
    m->set_y_m(s.center.y());
    m->set_z_m(s.center.z());
    m->set_radius_m(s.radius);
  }
  return t;
}

}  // namespace

TemplateCatalog::TemplateCatalog(const std::vector<std::string>& library_files,
                                 std::vector<std::string>* log) {
  templates_.push_back(PlainSphere());
  for (const std::string& file : library_files) {
    StatusOr<std::vector<ShapeTemplate>> read = ReadTemplateLibrary(file);
    if (!read.ok()) {
      if (log != nullptr) log->push_back(file + ": skipped: " + read.status().message());
      continue;
    }
    int added = 0;
    for (const ShapeTemplate& e : read.value()) {
      v1::ShapeTemplate t = FromEngine(e, file);
      if (Find(t.name()) != nullptr) {
        if (log != nullptr) log->push_back(file + ": " + t.name() + " already loaded, skipped");
        continue;
      }
      templates_.push_back(std::move(t));
      ++added;
    }
    if (log != nullptr) log->push_back(file + ": " + std::to_string(added) + " templates");
  }
  std::sort(templates_.begin(), templates_.end(),
            [](const auto& a, const auto& b) { return a.name() < b.name(); });
}

const v1::ShapeTemplate* TemplateCatalog::Find(const std::string& name) const {
  for (const v1::ShapeTemplate& t : templates_) {
    if (t.name() == name) return &t;
  }
  return nullptr;
}

}  // namespace graindem::server
