#include "server/job_validation.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "engine/physics/time_step.h"
#include "engine/scenes/scene.h"
#include "server/jobs/lab_job_from_proto.h"
#include "server/service_status.h"

namespace graindem::server {

namespace {

constexpr size_t kMaxDisplayName = 200;

grpc::Status CheckParticles(const SpecimenOptions& o, const std::string& field,
                            const ProblemLimits& limits) {
  const double n = jobs::EstimatedParticleCount(o);
  if (n > static_cast<double>(limits.max_bodies)) {
    return InvalidArgumentError(field + ": about " + std::to_string(static_cast<long long>(n)) +
                                " particles exceed this server's limit of " +
                                std::to_string(limits.max_bodies) +
                                " bodies (particle_count / total_mass_kg)");
  }
  return grpc::Status::OK;
}

// The fewest time steps a laboratory job can take, so that a job far beyond --max-steps (a
// shear velocity of 1e-300 m/s, a consolidation time limit of years) is refused at once instead
// of running for ever. Each consolidation may run to its max_time_s; each shear stage covers its
// travel max_shear_ratio · box_x at the velocity — given, or at most I · H / d_min · √(σn/ρ)
// when it comes from the inertial-number ceiling I (H ≤ the insertion height, d ≥ d_min).
// The step is the sphere rule's for the smallest grain (clump members are smaller still, so
// their jobs take more steps than this bound, never fewer).
double LabStepLowerBound(const SpecimenOptions& sp, const DirectShearOptions* shear, int tests,
                         double max_stress_pa, double* consolidation_steps) {
  const double t_r = RayleighTime(0.5 * sp.sizes.diameter_min_m, sp.density_kg_m3,
                                  sp.material.youngs_modulus_pa, sp.material.poisson_ratio);
  *consolidation_steps = sp.consolidation.max_time_s / (sp.rayleigh_fraction * t_r);
  if (shear == nullptr) return *consolidation_steps;
  double velocity = shear->shear_velocity_m_s;
  if (shear->max_inertial_number > 0.0) {
    const double stress = std::max(
        {max_stress_pa, shear->normal_stress_pa, sp.consolidation.target_stress_pa});
    velocity = shear->max_inertial_number * sp.height_m / sp.sizes.diameter_min_m *
               std::sqrt(stress / sp.density_kg_m3);
  }
  const double shear_steps =
      shear->max_shear_ratio * sp.box_x_m / (velocity * shear->rayleigh_fraction * t_r);
  return static_cast<double>(tests) * shear_steps;
}

grpc::Status CheckLabSteps(const SpecimenOptions& sp, const DirectShearOptions* shear, int tests,
                           double max_stress_pa, const std::string& field,
                           const ProblemLimits& limits) {
  double consolidation = 0.0;
  const double shear_steps = LabStepLowerBound(sp, shear, tests, max_stress_pa, &consolidation);
  const auto limit = static_cast<double>(limits.max_steps);
  auto refuse = [&](const std::string& what, double steps) {
    std::ostringstream os;
    os << field << "." << what << " needs at least " << std::setprecision(3) << steps
       << " time steps, above this server's limit of " << limits.max_steps << " steps";
    return InvalidArgumentError(os.str());
  };
  // Written so that NaN and infinite counts fail too.
  if (!(consolidation <= limit)) return refuse("consolidation.max_time_s", consolidation);
  if (shear != nullptr && !(shear_steps <= limit)) {
    return refuse(shear->max_inertial_number > 0.0 ? "max_inertial_number" : "shear_velocity_m_s",
                  shear_steps);
  }
  return grpc::Status::OK;
}

}  // namespace

bool IsValidRequestId(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
          c == '-' || c == '_' || c == '.')) {
      return false;
    }
  }
  return true;
}

grpc::Status ParseJobName(const std::string& name, const char* field, std::string* job_id) {
  return ToGrpcStatus(jobs::JobIdOfName(name, field, job_id));
}

grpc::Status ValidateSubmit(const v1::SubmitJobRequest& request, const ProblemLimits& limits,
                            const jobs::TemplateCatalog* catalog, ValidatedJob* validated) {
  if (!request.request_id().empty() && !IsValidRequestId(request.request_id())) {
    return InvalidArgumentError("request_id: 1-64 characters [A-Za-z0-9._-]");
  }
  if (!request.job_id().empty()) {
    std::string id;
    if (grpc::Status s = ParseJobName(request.job_id(), "job_id", &id); !s.ok()) return s;
  }
  if (!request.has_spec()) return InvalidArgumentError("spec: required");
  if (request.spec().display_name().size() > kMaxDisplayName) {
    return InvalidArgumentError("spec.display_name: at most 200 characters");
  }
  jobs::EngineJob* out = &validated->job;
  if (Status s = jobs::EngineJobOfSpec(request.spec(), catalog, out); !s.ok()) {
    return ToGrpcStatus(s);
  }
  switch (out->kind) {
    case v1::JOB_KIND_SPECIMEN: {
      if (grpc::Status s = CheckParticles(out->lab.specimen, "spec.specimen", limits); !s.ok()) {
        return s;
      }
      return CheckLabSteps(out->lab.specimen, nullptr, 0, 0.0, "spec.specimen", limits);
    }
    case v1::JOB_KIND_SHEAR_TEST: {
      // A stored specimen's steps are checked only for its shear, when it runs.
      if (!request.spec().shear_test().has_specimen()) return grpc::Status::OK;
      const std::string f = "spec.shear_test.specimen";
      if (grpc::Status s = CheckParticles(out->lab.specimen, f, limits); !s.ok()) return s;
      return CheckLabSteps(out->lab.specimen, &out->lab.shear, 1, 0.0, "spec.shear_test.shear",
                           limits);
    }
    case v1::JOB_KIND_CAMPAIGN: {
      const CampaignOptions& c = out->lab.campaign;
      if (grpc::Status s = CheckParticles(c.specimen, "spec.campaign.specimen", limits); !s.ok()) {
        return s;
      }
      double max_stress = 0.0;
      for (double s : c.normal_stresses_pa) max_stress = std::max(max_stress, s);
      return CheckLabSteps(c.specimen, &c.shear, static_cast<int>(c.normal_stresses_pa.size()),
                           max_stress, "spec.campaign.shear", limits);
    }
    case v1::JOB_KIND_TEMPLATE: {
      for (const std::string& name : out->template_build.names) {
        if (catalog->Find(name)) {
          return {grpc::StatusCode::ALREADY_EXISTS,
                  "spec.template_build.template_id: template '" + name + "' already exists"};
        }
      }
      return grpc::Status::OK;
    }
    default: break;
  }
  const char* field =
      request.spec().kind_case() == v1::JobSpec::kScene ? "spec.scene" : "spec.scene_json";
  const SceneDescription& scene = out->scene;
  const auto bodies = static_cast<std::int64_t>(scene.spheres.size() + scene.clumps.size());
  if (bodies > limits.max_bodies) {
    return InvalidArgumentError(std::string(field) + ".bodies: " + std::to_string(bodies) +
                                " bodies (spheres + clumps) exceed this server's limit of " +
                                std::to_string(limits.max_bodies));
  }
  auto spheres = static_cast<std::int64_t>(scene.spheres.size());
  for (const ClumpSpec& c : scene.clumps) {
    spheres += static_cast<std::int64_t>(
        scene.clump_types[static_cast<size_t>(c.type)].member_radii.size());
  }
  if (spheres > limits.max_spheres) {
    return InvalidArgumentError(std::string(field) + ".clumps: " + std::to_string(spheres) +
                                " member spheres (spheres + every clump's members) exceed this "
                                "server's limit of " + std::to_string(limits.max_spheres));
  }
  StatusOr<TimeStepChoice> dt = ChooseTimeStep(scene);
  if (!dt.ok()) return ToGrpcStatus(dt.status(), std::string(field) + ": ");
  const double steps = std::round(scene.duration / dt->time_step);
  // Written so that a NaN or infinite count fails too.
  if (!(steps <= static_cast<double>(limits.max_steps))) {
    std::ostringstream count;
    count << std::setprecision(3) << steps;
    return InvalidArgumentError(std::string(field) + ".duration_s: " +
                                std::to_string(scene.duration) + " s needs " + count.str() +
                                " steps, above this server's limit of " +
                                std::to_string(limits.max_steps) + " steps");
  }
  validated->steps = static_cast<std::int64_t>(steps);
  return grpc::Status::OK;
}

}  // namespace graindem::server
