#include "server/job_validation.h"

#include <google/protobuf/util/json_util.h>

#include <cmath>

#include "server/jobs/scene_from_proto.h"
#include "server/service_status.h"

namespace graindem::server {

namespace {

constexpr size_t kMaxDisplayName = 200;

grpc::Status NotYetAvailable(const char* field, const char* what) {
  return FailedPreconditionError(std::string(field) + ": " + what +
                                 " jobs are not available on this server yet; submit a generic "
                                 "scene (spec.scene or spec.scene_json) instead");
}

}  // namespace

bool IsValidJobId(const std::string& id) {
  if (id.empty() || id.size() > 63 || id[0] < 'a' || id[0] > 'z') return false;
  for (char c : id) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-')) return false;
  }
  return true;
}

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
  const std::string prefix = "jobs/";
  if (name.rfind(prefix, 0) != 0 || !IsValidJobId(name.substr(prefix.size()))) {
    return InvalidArgumentError(std::string(field) + ": '" + name +
                                "' is not a job name; expected jobs/{id} with id of 1-63 "
                                "characters [a-z0-9-] starting with a letter");
  }
  *job_id = name.substr(prefix.size());
  return grpc::Status::OK;
}

grpc::Status SceneOfSpec(const v1::JobSpec& spec, ValidatedJob* out) {
  switch (spec.kind_case()) {
    case v1::JobSpec::kScene: {
      StatusOr<SceneDescription> scene = jobs::SceneFromProto(spec.scene());
      if (!scene.ok()) return ToGrpcStatus(scene.status(), "spec.scene.");
      google::protobuf::util::JsonPrintOptions print;
      print.preserve_proto_field_names = true;
      out->scene_json.clear();
      if (!google::protobuf::util::MessageToJsonString(spec.scene(), &out->scene_json, print).ok()) {
        return InternalError("spec.scene: cannot be written as JSON");
      }
      out->scene = std::move(scene.value());
      out->kind = v1::JOB_KIND_SCENE;
      return grpc::Status::OK;
    }
    case v1::JobSpec::kSceneJson: {
      StatusOr<v1::Scene> parsed = jobs::ParseSceneJson(spec.scene_json());
      if (!parsed.ok()) return ToGrpcStatus(parsed.status(), "spec.scene_json: ");
      StatusOr<SceneDescription> scene = jobs::SceneFromProto(parsed.value());
      if (!scene.ok()) return ToGrpcStatus(scene.status(), "spec.scene_json: ");
      out->scene = std::move(scene.value());
      out->scene_json = spec.scene_json();
      out->kind = v1::JOB_KIND_SCENE;
      return grpc::Status::OK;
    }
    case v1::JobSpec::kSpecimen: return NotYetAvailable("spec.specimen", "specimen generation");
    case v1::JobSpec::kShearTest: return NotYetAvailable("spec.shear_test", "direct shear test");
    case v1::JobSpec::kCampaign: return NotYetAvailable("spec.campaign", "campaign");
    case v1::JobSpec::KIND_NOT_SET: break;
  }
  return InvalidArgumentError(
      "spec: set one job kind: scene, scene_json, specimen, shear_test or campaign");
}

grpc::Status ValidateSubmit(const v1::SubmitJobRequest& request, const ProblemLimits& limits,
                            ValidatedJob* out) {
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
  if (grpc::Status s = SceneOfSpec(request.spec(), out); !s.ok()) return s;
  const char* field =
      request.spec().kind_case() == v1::JobSpec::kScene ? "spec.scene" : "spec.scene_json";
  const auto bodies = static_cast<std::int64_t>(out->scene.spheres.size());
  if (bodies > limits.max_bodies) {
    return InvalidArgumentError(std::string(field) + ".bodies: " + std::to_string(bodies) +
                                " bodies exceed this server's limit of " +
                                std::to_string(limits.max_bodies));
  }
  StatusOr<TimeStepChoice> dt = ChooseTimeStep(out->scene);
  if (!dt.ok()) return ToGrpcStatus(dt.status(), std::string(field) + ": ");
  const double steps = std::round(out->scene.duration / dt->time_step);
  if (steps > static_cast<double>(limits.max_steps)) {
    return InvalidArgumentError(std::string(field) + ".duration_s: " +
                                std::to_string(out->scene.duration) + " s needs " +
                                std::to_string(static_cast<long long>(steps)) +
                                " steps, above this server's limit of " +
                                std::to_string(limits.max_steps) + " steps");
  }
  out->steps = static_cast<std::int64_t>(steps);
  return grpc::Status::OK;
}

}  // namespace graindem::server
