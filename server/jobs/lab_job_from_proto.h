// Laboratory job specs (graindem.v1 SpecimenSpec, ShearOptions, ShearTestSpec, CampaignSpec)
// → engine options, field by field. Zero / empty fields take the paper's defaults (see
// proto/graindem/v1/jobs.proto); every error is INVALID_ARGUMENT naming the proto field path
// (e.g. "spec.campaign.specimen.diameter_min_m") and its allowed range.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/scenes/campaign.h"
#include "engine/scenes/direct_shear.h"
#include "engine/scenes/specimen.h"
#include "graindem/v1/jobs.pb.h"
#include "graindem/v1/templates.pb.h"

namespace graindem::jobs {

// Finds a template by name ("templates/{id}"): a copy (the catalog may change meanwhile), or
// nothing when there is none.
using TemplateLookup = std::function<std::optional<v1::ShapeTemplate>(const std::string& name)>;

// `field` is the path of the spec in the request, e.g. "spec.specimen".
StatusOr<SpecimenOptions> SpecimenOptionsFromProto(const v1::SpecimenSpec& spec,
                                                   const std::string& field,
                                                   const TemplateLookup& templates);
StatusOr<DirectShearOptions> ShearOptionsFromProto(const v1::ShearOptions& spec,
                                                   const std::string& field);
StatusOr<CampaignOptions> CampaignOptionsFromProto(const v1::CampaignSpec& spec,
                                                   const std::string& field,
                                                   const TemplateLookup& templates);

// Particle count a specimen spec will insert (exact for particle_count, an estimate from the
// mean particle mass for total_mass_kg), for the server's problem-size limit.
double EstimatedParticleCount(const SpecimenOptions& options);

}  // namespace graindem::jobs
