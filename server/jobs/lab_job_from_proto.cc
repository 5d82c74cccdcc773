#include "server/jobs/lab_job_from_proto.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "engine/core/number_text.h"
#include "engine/scenes/accuracy_presets.h"
#include "engine/scenes/template_shape_source.h"

namespace graindem::jobs {

namespace {

// The engine names fields from its own roots ("specimen.", "consolidation.", "direct_shear.");
// the user sees the proto path of the field they sent.
Status Reprefix(const Status& s, const std::string& engine_root, const std::string& proto_root) {
  if (s.ok()) return s;
  std::string m = s.message();
  if (m.rfind(engine_root, 0) == 0) m = proto_root + m.substr(engine_root.size());
  return Status(s.code(), m);
}

struct NumericField {
  double value;
  const char* name;
  const char* unit;
};

// Every numeric field of a spec is ≥ 0 and finite (0 → the default).
Status NonNegative(std::initializer_list<NumericField> fields, const std::string& prefix) {
  for (const NumericField& x : fields) {
    if (!(x.value >= 0.0) || !std::isfinite(x.value)) {
      return InvalidArgument(prefix + x.name + " = " + NumberText(x.value) +
                             " is outside the allowed range [0, inf) " + x.unit + " (0 → default)");
    }
  }
  return Status::Ok();
}

template <class T>
void Set(double v, T& target) {
  if (v != 0.0) target = v;
}

// The preset an `accuracy` field asks for: nullptr for ACCURACY_UNSPECIFIED (the knobs as
// given); INVALID_ARGUMENT with the allowed names for a value this server does not know.
StatusOr<const AccuracyPreset*> PresetFromProto(v1::Accuracy a, const std::string& prefix) {
  switch (a) {
    case v1::ACCURACY_UNSPECIFIED: return static_cast<const AccuracyPreset*>(nullptr);
    case v1::ACCURACY_FAST: return &kFastAccuracy;
    case v1::ACCURACY_DEFAULT: return &kDefaultAccuracy;
    case v1::ACCURACY_ACCURATE: return &kAccurateAccuracy;
    case v1::ACCURACY_CAMPAIGN: return &kCampaignAccuracy;
    default: break;
  }
  std::string names;
  for (int k = v1::Accuracy_MIN; k <= v1::Accuracy_MAX; ++k) {
    if (!v1::Accuracy_IsValid(k)) continue;
    names += (names.empty() ? "" : ", ") + v1::Accuracy_Name(static_cast<v1::Accuracy>(k));
  }
  return InvalidArgument(prefix + "accuracy = " + std::to_string(static_cast<int>(a)) +
                         " is not one of " + names);
}

// A preset sets its knobs; giving the knob too is ambiguous, so it is refused.
Status PresetConflict(v1::Accuracy a, const std::string& prefix, const char* knob,
                      const std::string& what_it_sets) {
  return InvalidArgument(prefix + knob + ": set either accuracy (" + v1::Accuracy_Name(a) +
                         " sets " + what_it_sets + ") or " + knob + ", not both");
}

// A preset sets the step as a fraction of the critical time of either rule (0.1 t_R or 0.1
// t_crit for the default preset); giving a fraction too is refused.
Status StepConflict(v1::Accuracy a, const std::string& prefix, const AccuracyPreset& p,
                    double rayleigh_fraction, double contact_fraction) {
  const std::string sets = "it to " + NumberText(p.rayleigh_fraction);
  if (rayleigh_fraction != 0.0) return PresetConflict(a, prefix, "rayleigh_fraction", sets);
  if (contact_fraction != 0.0) return PresetConflict(a, prefix, "contact_fraction", sets);
  return Status::Ok();
}

// time_step_rule ("" → the engine's default) and contact_fraction (0 → as set by a preset, or
// the default; (0, 0.3]).
Status TimeStepRuleFromProto(const std::string& rule, double contact_fraction,
                             const std::string& prefix, TimeStepRule& rule_out,
                             double& fraction_out) {
  if (!rule.empty()) {
    StatusOr<TimeStepRule> r = ParseTimeStepRule(rule, prefix + "time_step_rule");
    if (!r.ok()) return r.status();
    rule_out = r.value();
  }
  if (contact_fraction > kMaxContactFraction) {
    return InvalidArgument(prefix + "contact_fraction = " + NumberText(contact_fraction) +
                           " is outside the allowed range (0, " + NumberText(kMaxContactFraction) +
                           "] (0 → " + NumberText(kDefaultContactFraction) + ")");
  }
  if (contact_fraction != 0.0) fraction_out = contact_fraction;
  return Status::Ok();
}

Vec3 Moments(const v1::ShapeTemplate& t) {
  return Vec3(t.principal_moment_1_m5(), t.principal_moment_2_m5(), t.principal_moment_3_m5());
}

}  // namespace

StatusOr<SpecimenOptions> SpecimenOptionsFromProto(const v1::SpecimenSpec& spec,
                                                   const std::string& field,
                                                   const TemplateLookup& templates) {
  SpecimenOptions o;
  const std::string f = field + ".";
  Status checked = NonNegative(
      {{spec.box_size_m().x(), "box_size_m.x", "m"},
       {spec.box_size_m().y(), "box_size_m.y", "m"},
       {spec.box_size_m().z(), "box_size_m.z", "m"},
       {spec.density_kg_m3(), "density_kg_m3", "kg/m3"},
       {spec.total_mass_kg(), "total_mass_kg", "kg"},
       {spec.diameter_min_m(), "diameter_min_m", "m"},
       {spec.diameter_max_m(), "diameter_max_m", "m"},
       {spec.target_stress_pa(), "target_stress_pa", "Pa"},
       {spec.rayleigh_fraction(), "rayleigh_fraction", ""},
       {spec.wall_speed_m_s(), "wall_speed_m_s", "m/s"},
       {spec.max_time_s(), "max_time_s", "s"},
       {spec.contact_fraction(), "contact_fraction", ""}},
      f);
  if (!checked.ok()) return checked;
  if (spec.particle_count() < 0) {
    return InvalidArgument(f + "particle_count = " + std::to_string(spec.particle_count()) +
                           " is outside the allowed range [0, inf) (0 → total_mass_kg)");
  }
  Set(spec.box_size_m().x(), o.box_x_m);
  Set(spec.box_size_m().y(), o.box_y_m);
  Set(spec.box_size_m().z(), o.height_m);
  Set(spec.density_kg_m3(), o.density_kg_m3);
  o.count = spec.particle_count();
  Set(spec.total_mass_kg(), o.total_mass_kg);
  Set(spec.diameter_min_m(), o.sizes.diameter_min_m);
  Set(spec.diameter_max_m(), o.sizes.diameter_max_m);
  o.sizes.basis = spec.size_basis() == v1::SIZE_BASIS_BY_NUMBER ? SizeBasis::kByNumber
                                                                : SizeBasis::kByMass;
  Set(spec.target_stress_pa(), o.consolidation.target_stress_pa);
  StatusOr<const AccuracyPreset*> preset = PresetFromProto(spec.accuracy(), f);
  if (!preset.ok()) return preset.status();
  if (const AccuracyPreset* p = preset.value()) {
    if (Status s = StepConflict(spec.accuracy(), f, *p, spec.rayleigh_fraction(),
                                spec.contact_fraction());
        !s.ok()) {
      return s;
    }
    o.rayleigh_fraction = p->rayleigh_fraction;
    o.contact_fraction = p->rayleigh_fraction;  // the same fraction of either rule's time
  }
  Set(spec.rayleigh_fraction(), o.rayleigh_fraction);
  if (Status s = TimeStepRuleFromProto(spec.time_step_rule(), spec.contact_fraction(), f,
                                       o.time_step_rule, o.contact_fraction);
      !s.ok()) {
    return s;
  }
  Set(spec.wall_speed_m_s(), o.consolidation.wall_speed_m_s);
  Set(spec.max_time_s(), o.consolidation.max_time_s);
  if (spec.seed() != 0) o.seed = spec.seed();
  if (spec.has_material()) {
    const v1::Material& m = spec.material();
    if (!m.name().empty()) o.material.name = m.name();
    if (m.has_youngs_modulus_pa()) o.material.youngs_modulus_pa = m.youngs_modulus_pa();
    if (m.has_poisson_ratio()) o.material.poisson_ratio = m.poisson_ratio();
    if (m.has_restitution()) o.material.restitution = m.restitution();
    if (m.has_friction()) o.material.friction = m.friction();
    o.material.rolling_friction = m.rolling_friction();
    if (Status s = ValidateMaterial(o.material, f + "material"); !s.ok()) return s;
  }
  if (spec.template_names_size() > 0) {
    std::vector<TemplateShape> shapes;
    std::string names;
    for (int k = 0; k < spec.template_names_size(); ++k) {
      const std::string& name = spec.template_names(k);
      const std::optional<v1::ShapeTemplate> t =
          templates ? templates(name) : std::nullopt;
      const std::string at = f + "template_names[" + std::to_string(k) + "]";
      if (!t) return NotFound(at + ": no template '" + name + "' on this server");
      if (t->spheres_size() == 0) {
        return FailedPrecondition(at + ": template '" + name + "' has no member spheres");
      }
      TemplateShape shape;
      shape.name = name.substr(name.find('/') + 1);
      for (const v1::MemberSphere& m : t->spheres()) {
        shape.members.push_back(Sphere{Vec3(m.x_m(), m.y_m(), m.z_m()), m.radius_m()});
      }
      shape.volume_m3 = t->volume_m3();
      shape.principal_moments_m5 = Moments(*t);
      shapes.push_back(std::move(shape));
      names += (k > 0 ? "," : "") + shapes.back().name;
    }
    StatusOr<TemplateShapeSource> source = TemplateShapeSource::Create(shapes, names);
    if (!source.ok()) return Reprefix(source.status(), "specimen.", f);
    o.shape_source = std::make_shared<TemplateShapeSource>(std::move(source.value()));
  }
  Status s = ValidateSpecimenOptions(o);
  s = Reprefix(s, "specimen.", f);
  s = Reprefix(s, "consolidation.", f);
  if (!s.ok()) return s;
  return o;
}

StatusOr<DirectShearOptions> ShearOptionsFromProto(const v1::ShearOptions& spec,
                                                   const std::string& field) {
  DirectShearOptions o;
  const std::string f = field + ".";
  Status checked = NonNegative(
      {{spec.normal_stress_pa(), "normal_stress_pa", "Pa"},
       {spec.shear_velocity_m_s(), "shear_velocity_m_s", "m/s"},
       {spec.max_shear_ratio(), "max_shear_ratio", ""},
       {spec.rayleigh_fraction(), "rayleigh_fraction", ""},
       {spec.residual_from_ratio(), "residual_from_ratio", ""},
       {spec.contact_fraction(), "contact_fraction", ""}},
      f);
  if (!checked.ok()) return checked;
  Set(spec.normal_stress_pa(), o.normal_stress_pa);
  // A preset sets the time step and, through its inertial-number ceiling, the velocity; the
  // velocity itself is computed from the specimen when the test starts (ResolveShearRate).
  StatusOr<const AccuracyPreset*> preset = PresetFromProto(spec.accuracy(), f);
  if (!preset.ok()) return preset.status();
  if (const AccuracyPreset* p = preset.value()) {
    if (Status s = StepConflict(spec.accuracy(), f, *p, spec.rayleigh_fraction(),
                                spec.contact_fraction());
        !s.ok()) {
      return s;
    }
    if (spec.shear_velocity_m_s() != 0.0) {
      return PresetConflict(spec.accuracy(), f, "shear_velocity_m_s",
                            "it from the inertial number I = " +
                                NumberText(p->max_inertial_number) + " when the test starts");
    }
    o.rayleigh_fraction = p->rayleigh_fraction;
    o.contact_fraction = p->rayleigh_fraction;
    o.max_inertial_number = p->max_inertial_number;
    o.accuracy = std::string(p->name);
  }
  Set(spec.shear_velocity_m_s(), o.shear_velocity_m_s);
  Set(spec.max_shear_ratio(), o.max_shear_ratio);
  Set(spec.rayleigh_fraction(), o.rayleigh_fraction);
  // The engine accepts up to 0.3 t_R, but a shear test loses its peak there without any sign
  // of trouble (peak τ −6 % at 0.25, −38 % at 0.3; docs/stability.md).
  if (o.rayleigh_fraction > 0.2) {
    return InvalidArgument(f + "rayleigh_fraction = " + NumberText(o.rayleigh_fraction) +
                           " is outside the allowed range (0, 0.2] for a shear test (the peak "
                           "shear stress is 6 % low at 0.25 and 38 % low at 0.3)");
  }
  if (Status s = TimeStepRuleFromProto(spec.time_step_rule(), spec.contact_fraction(), f,
                                       o.time_step_rule, o.contact_fraction);
      !s.ok()) {
    return s;
  }
  if (spec.has_friction()) o.friction = spec.friction();
  if (spec.has_wall_friction()) o.wall_friction = spec.wall_friction();
  o.moving_half = spec.moving_half() == v1::SHEARED_HALF_UPPER ? ShearedHalf::kUpper
                                                               : ShearedHalf::kLower;
  switch (spec.force_measure()) {
    case v1::SHEAR_FORCE_MEASURE_FIXED_HALF: o.force_measure = ShearForceMeasure::kFixedHalf; break;
    case v1::SHEAR_FORCE_MEASURE_MEAN_OF_HALVES:
      o.force_measure = ShearForceMeasure::kMeanOfHalves;
      break;
    default: o.force_measure = ShearForceMeasure::kMovingHalf; break;
  }
  o.area = spec.area() == v1::SHEAR_AREA_CORRECTED ? ShearArea::kCorrected : ShearArea::kNominal;
  // Residual from 3/4 of the travel (the engine default, 0.15 of 0.20), and the default
  // snapshots that fall within the travel, when the travel is not the default one.
  o.residual_from_ratio = spec.residual_from_ratio() != 0.0 ? spec.residual_from_ratio()
                                                            : 0.75 * o.max_shear_ratio;
  if (spec.snapshot_ratios_size() > 0) {
    o.snapshot_ratios.assign(spec.snapshot_ratios().begin(), spec.snapshot_ratios().end());
  } else {
    std::erase_if(o.snapshot_ratios, [&](double r) { return r > o.max_shear_ratio + 1e-12; });
  }
  if (Status s = ValidateDirectShearOptions(o); !s.ok()) return Reprefix(s, "direct_shear.", f);
  return o;
}

StatusOr<CampaignOptions> CampaignOptionsFromProto(const v1::CampaignSpec& spec,
                                                   const std::string& field,
                                                   const TemplateLookup& templates) {
  CampaignOptions o;
  StatusOr<SpecimenOptions> specimen =
      SpecimenOptionsFromProto(spec.specimen(), field + ".specimen", templates);
  if (!specimen.ok()) return specimen.status();
  o.specimen = std::move(specimen.value());
  StatusOr<DirectShearOptions> shear = ShearOptionsFromProto(spec.shear(), field + ".shear");
  if (!shear.ok()) return shear.status();
  o.shear = std::move(shear.value());
  if (spec.shear().normal_stress_pa() != 0.0) {
    return InvalidArgument(field +
                           ".shear.normal_stress_pa: must be 0 in a campaign (each test is "
                           "sheared at its own normal_stresses_pa)");
  }
  if (spec.normal_stresses_pa_size() > 0) {
    o.normal_stresses_pa.assign(spec.normal_stresses_pa().begin(), spec.normal_stresses_pa().end());
  }
  if (o.normal_stresses_pa.size() < 2 || o.normal_stresses_pa.size() > 16) {
    return InvalidArgument(field + ".normal_stresses_pa: 2 to 16 stresses (got " +
                           std::to_string(o.normal_stresses_pa.size()) + ")");
  }
  for (size_t k = 0; k < o.normal_stresses_pa.size(); ++k) {
    const double sn = o.normal_stresses_pa[k];
    if (!(sn > 0.0) || !std::isfinite(sn)) {
      return InvalidArgument(field + ".normal_stresses_pa[" + std::to_string(k) +
                             "] = " + NumberText(sn) + " is outside the allowed range (0, inf) Pa");
    }
  }
  return o;
}

double EstimatedParticleCount(const SpecimenOptions& o) {
  if (o.count > 0) return o.count;
  const double d0 = o.sizes.diameter_min_m, d1 = o.sizes.diameter_max_m;
  // Mean of d³: by number (d uniform in [d0, d1]) (d1⁴ − d0⁴) / (4 (d1 − d0)); by mass (number
  // density ∝ d⁻³) 2 (d1 − d0) / (d0⁻² − d1⁻²); d0³ when d0 = d1.
  const double mean_d3 =
      !(d1 > d0) ? d0 * d0 * d0
      : o.sizes.basis == SizeBasis::kByNumber
          ? (std::pow(d1, 4) - std::pow(d0, 4)) / (4.0 * (d1 - d0))
          : 2.0 * (d1 - d0) / (1.0 / (d0 * d0) - 1.0 / (d1 * d1));
  const double mean_mass = std::numbers::pi / 6.0 * std::max(mean_d3, 1e-300) * o.density_kg_m3;
  return o.total_mass_kg / mean_mass;
}

}  // namespace graindem::jobs
