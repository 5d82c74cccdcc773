// Shape templates (engine/shape/shape_template.h) → graindem.v1.ShapeTemplate, as the Templates
// service lists them and specimen jobs look them up: names, descriptors, clump accuracy and
// fidelity, member spheres. The plain sphere of the built-in library is made here too.
#pragma once

#include <string>

#include "engine/shape/shape_template.h"
#include "graindem/v1/templates.pb.h"

namespace graindem::jobs {

// A library template's name mapped onto the template-id alphabet [a-z0-9-] (lower case, other
// characters → '-').
std::string TemplateIdOf(const std::string& name);

// `library` is what the proto's `library` field says (a path, "builtin:{file}", "created").
v1::ShapeTemplate TemplateToProto(const ShapeTemplate& t, const std::string& library);

// templates/sphere: a sphere of 1 mm diameter (specimen jobs scale templates to their size
// distribution).
v1::ShapeTemplate PlainSphereTemplateProto();

}  // namespace graindem::jobs
