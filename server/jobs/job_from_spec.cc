#include "server/jobs/job_from_spec.h"

#include <google/protobuf/util/json_util.h>

#include "server/jobs/lab_job_from_proto.h"
#include "server/jobs/scene_from_proto.h"

namespace graindem::jobs {

namespace {

// The same error with the field path in front of its message.
Status Prefixed(const Status& s, const std::string& prefix) {
  return {s.code(), prefix + s.message()};
}

}  // namespace

bool IsValidJobId(const std::string& id) {
  if (id.empty() || id.size() > 63 || id[0] < 'a' || id[0] > 'z') return false;
  for (char c : id) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-')) return false;
  }
  return true;
}

Status JobIdOfName(const std::string& name, const std::string& field, std::string* job_id) {
  const std::string prefix = "jobs/";
  if (name.rfind(prefix, 0) != 0 || !IsValidJobId(name.substr(prefix.size()))) {
    return InvalidArgument(field + ": '" + name +
                           "' is not a job name; expected jobs/{id} with id of 1-63 "
                           "characters [a-z0-9-] starting with a letter");
  }
  *job_id = name.substr(prefix.size());
  return Status::Ok();
}

Status EngineJobOfSpec(const v1::JobSpec& spec, const TemplateCatalog* catalog, EngineJob* out) {
  TemplateLookup templates;
  if (catalog != nullptr) templates = [catalog](const std::string& n) { return catalog->Find(n); };
  switch (spec.kind_case()) {
    case v1::JobSpec::kScene: {
      StatusOr<SceneDescription> scene = SceneFromProto(spec.scene());
      if (!scene.ok()) return Prefixed(scene.status(), "spec.scene.");
      google::protobuf::util::JsonPrintOptions print;
      print.preserve_proto_field_names = true;
      out->scene_json.clear();
      if (!google::protobuf::util::MessageToJsonString(spec.scene(), &out->scene_json, print).ok()) {
        return Internal("spec.scene: cannot be written as JSON");
      }
      out->scene = std::move(scene.value());
      out->kind = v1::JOB_KIND_SCENE;
      return Status::Ok();
    }
    case v1::JobSpec::kSceneJson: {
      StatusOr<v1::Scene> parsed = ParseSceneJson(spec.scene_json());
      if (!parsed.ok()) return Prefixed(parsed.status(), "spec.scene_json: ");
      StatusOr<SceneDescription> scene = SceneFromProto(parsed.value());
      if (!scene.ok()) return Prefixed(scene.status(), "spec.scene_json: ");
      out->scene = std::move(scene.value());
      out->scene_json = spec.scene_json();
      out->kind = v1::JOB_KIND_SCENE;
      return Status::Ok();
    }
    case v1::JobSpec::kSpecimen: {
      StatusOr<SpecimenOptions> o =
          SpecimenOptionsFromProto(spec.specimen(), "spec.specimen", templates);
      if (!o.ok()) return o.status();
      out->kind = out->lab.kind = v1::JOB_KIND_SPECIMEN;
      out->lab.specimen = std::move(o.value());
      return Status::Ok();
    }
    case v1::JobSpec::kShearTest: {
      const v1::ShearTestSpec& st = spec.shear_test();
      StatusOr<DirectShearOptions> shear = ShearOptionsFromProto(st.shear(), "spec.shear_test.shear");
      if (!shear.ok()) return shear.status();
      out->kind = out->lab.kind = v1::JOB_KIND_SHEAR_TEST;
      out->lab.shear = std::move(shear.value());
      if (st.has_specimen()) {
        StatusOr<SpecimenOptions> o =
            SpecimenOptionsFromProto(st.specimen(), "spec.shear_test.specimen", templates);
        if (!o.ok()) return o.status();
        out->lab.specimen = std::move(o.value());
        return Status::Ok();
      }
      if (st.specimen_job().empty()) {
        return InvalidArgument(
            "spec.shear_test: set specimen_job (a SUCCEEDED specimen job) or specimen");
      }
      return JobIdOfName(st.specimen_job(), "spec.shear_test.specimen_job", &out->specimen_job_id);
    }
    case v1::JobSpec::kCampaign: {
      StatusOr<CampaignOptions> o =
          CampaignOptionsFromProto(spec.campaign(), "spec.campaign", templates);
      if (!o.ok()) return o.status();
      out->kind = out->lab.kind = v1::JOB_KIND_CAMPAIGN;
      out->lab.campaign = std::move(o.value());
      return Status::Ok();
    }
    case v1::JobSpec::kTemplateBuild: {
      if (catalog == nullptr) {
        return FailedPrecondition("spec.template_build: this server has no template library");
      }
      StatusOr<TemplateBuild> b = TemplateBuildFromProto(
          spec.template_build(), "spec.template_build",
          [catalog](const std::string& n) { return catalog->Surface(n); }, catalog->BuiltinClumps());
      if (!b.ok()) return b.status();
      out->kind = v1::JOB_KIND_TEMPLATE;
      out->template_build = std::move(b.value());
      return Status::Ok();
    }
    case v1::JobSpec::KIND_NOT_SET: break;
  }
  return InvalidArgument(
      "spec: set one job kind: scene, scene_json, specimen, shear_test, campaign or template_build");
}

std::vector<std::string> TemplatesNamedBy(const v1::JobSpec& spec) {
  std::vector<std::string> names;
  auto add = [&names](const auto& list) { names.insert(names.end(), list.begin(), list.end()); };
  switch (spec.kind_case()) {
    case v1::JobSpec::kSpecimen: add(spec.specimen().template_names()); break;
    case v1::JobSpec::kShearTest: add(spec.shear_test().specimen().template_names()); break;
    case v1::JobSpec::kCampaign: add(spec.campaign().specimen().template_names()); break;
    case v1::JobSpec::kTemplateBuild: add(spec.template_build().virtual_sand().source_templates()); break;
    default: break;
  }
  return names;
}

}  // namespace graindem::jobs
