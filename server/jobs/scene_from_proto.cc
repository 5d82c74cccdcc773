#include "server/jobs/scene_from_proto.h"

#include <google/protobuf/util/json_util.h>

#include <fstream>
#include <sstream>
#include <unordered_map>

namespace graindem::jobs {
namespace {

Vec3 ToVec(const v1::Vector3& v) { return {v.x(), v.y(), v.z()}; }

std::string At(const char* what, int i) { return std::string(what) + "[" + std::to_string(i) + "]"; }

StatusOr<Index> MaterialIndex(const MaterialTable& table, const std::string& name,
                              const std::string& field) {
  if (name.empty()) return Index{0};
  const int i = table.find(name);
  if (i < 0) return InvalidArgument(field + " = '" + name + "' is not a defined material name");
  return Index{i};
}

}  // namespace

StatusOr<v1::Scene> ParseSceneJson(const std::string& json) {
  v1::Scene scene;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(json, &scene, options);
  if (!status.ok()) {
    return InvalidArgument("invalid scene JSON: " + std::string(status.message()));
  }
  return scene;
}

Status TooMany(const char* field, int n, int limit) {
  return InvalidArgument(std::string(field) + ": " + std::to_string(n) +
                         " entries are more than the allowed " + std::to_string(limit));
}

StatusOr<SceneDescription> SceneFromProto(const v1::Scene& in) {
  // Sizes first, before anything is built from them (the material table is n², a member list
  // per clump type): a small request must not make the server allocate without bound.
  if (in.materials_size() > kMaxMaterials) {
    return TooMany("materials", in.materials_size(), kMaxMaterials);
  }
  if (in.clump_types_size() > kMaxClumpTypes) {
    return TooMany("clump_types", in.clump_types_size(), kMaxClumpTypes);
  }
  for (int i = 0; i < in.clump_types_size(); ++i) {
    if (in.clump_types(i).members_size() > kMaxMembersPerClumpType) {
      return TooMany((At("clump_types", i) + ".members").c_str(), in.clump_types(i).members_size(),
                     kMaxMembersPerClumpType);
    }
  }
  if (in.walls_size() > kMaxWalls) return TooMany("walls", in.walls_size(), kMaxWalls);
  SceneDescription out;
  for (int i = 0; i < in.materials_size(); ++i) {
    const v1::Material& m = in.materials(i);
    const std::string at = At("materials", i);
    const char* missing = !m.has_youngs_modulus_pa() ? "youngs_modulus_pa (range (0, inf) Pa)"
                          : !m.has_poisson_ratio()   ? "poisson_ratio (range (-1, 0.5))"
                          : !m.has_restitution()     ? "restitution (range (0, 1])"
                          : !m.has_friction()        ? "friction (range [0, inf))"
                                                     : nullptr;
    if (missing != nullptr) return InvalidArgument(at + "." + missing + " is required");
    for (int k = 0; k < i; ++k) {
      if (in.materials(k).name() == m.name()) {
        return InvalidArgument(at + ".name = '" + m.name() + "' is used twice");
      }
    }
    out.materials.push_back(Material{m.name(), m.youngs_modulus_pa(), m.poisson_ratio(),
                                     m.restitution(), m.friction(), m.rolling_friction()});
  }
  if (out.materials.empty()) return InvalidArgument("materials: at least one material is required");
  const MaterialTable table(out.materials);

  for (int i = 0; i < in.bodies_size(); ++i) {
    const v1::Sphere& b = in.bodies(i);
    SphereSpec s;
    s.position = ToVec(b.position_m());
    s.velocity = ToVec(b.velocity_m_s());
    s.angular_velocity = ToVec(b.angular_velocity_rad_s());
    s.radius = b.radius_m();
    s.density = b.density_kg_m3();
    auto mat = MaterialIndex(table, b.material(), At("bodies", i) + ".material");
    if (!mat.ok()) return mat.status();
    s.material = mat.value();
    out.spheres.push_back(s);
  }
  std::unordered_map<std::string, Index> clump_type_index;
  for (int i = 0; i < in.clump_types_size(); ++i) {
    const v1::ClumpType& t = in.clump_types(i);
    ClumpType type;
    type.name = t.name();
    if (!clump_type_index.emplace(t.name(), static_cast<Index>(i)).second) {
      return InvalidArgument(At("clump_types", i) + ".name = '" + t.name() + "' is used twice");
    }
    for (const v1::ClumpMember& m : t.members()) {
      type.member_offsets.push_back(ToVec(m.offset_m()));
      type.member_radii.push_back(m.radius_m());
    }
    type.mass = t.mass_kg();
    type.volume = t.volume_m3();
    type.principal_inertia = ToVec(t.principal_inertia_kg_m2());
    out.clump_types.push_back(type);
  }
  for (int i = 0; i < in.clumps_size(); ++i) {
    const v1::Clump& c = in.clumps(i);
    ClumpSpec spec;
    const auto found = clump_type_index.find(c.type());
    const Index type = found == clump_type_index.end() ? Index{-1} : found->second;
    if (type < 0) {
      return InvalidArgument(At("clumps", i) + ".type = '" + c.type() +
                             "' is not a defined clump type name");
    }
    spec.type = type;
    auto mat = MaterialIndex(table, c.material(), At("clumps", i) + ".material");
    if (!mat.ok()) return mat.status();
    spec.material = mat.value();
    spec.position = ToVec(c.position_m());
    spec.velocity = ToVec(c.velocity_m_s());
    spec.angular_velocity = ToVec(c.angular_velocity_rad_s());
    if (c.has_orientation()) {
      const v1::Quaternion& q = c.orientation();
      spec.orientation = Quat(q.w(), q.x(), q.y(), q.z());
    }
    out.clumps.push_back(spec);
  }
  for (int i = 0; i < in.walls_size(); ++i) {
    const v1::Wall& w = in.walls(i);
    Wall wall;
    wall.name = w.name().empty() ? At("wall", i) : w.name();
    auto mat = MaterialIndex(table, w.material(), At("walls", i) + ".material");
    if (!mat.ok()) return mat.status();
    wall.material = mat.value();
    wall.velocity = ToVec(w.velocity_m_s());
    if (w.has_plane()) {
      wall.kind = WallKind::kPlane;
      wall.point = ToVec(w.plane().point_m());
      wall.normal = ToVec(w.plane().normal());
    } else if (w.has_plate()) {
      wall.kind = WallKind::kPlate;
      wall.point = ToVec(w.plate().center_m());
      wall.normal = ToVec(w.plate().normal());
      wall.axis_u = ToVec(w.plate().axis_u());
      wall.half_u = w.plate().half_size_u_m();
      wall.half_v = w.plate().half_size_v_m();
    } else {
      return InvalidArgument(At("walls", i) + ": one of 'plane' or 'plate' is required");
    }
    out.walls.push_back(wall);
  }
  out.gravity = ToVec(in.gravity_m_s2());
  out.time_step = in.time_step().dt_s();
  out.rayleigh_fraction = in.time_step().rayleigh_fraction();
  out.force_time_step = in.time_step().force();
  if (!in.time_step().rule().empty()) {
    auto rule = ParseTimeStepRule(in.time_step().rule(), "time_step.rule");
    if (!rule.ok()) return rule.status();
    out.time_step_rule = rule.value();
  }
  out.contact_fraction = in.time_step().contact_fraction();
  out.duration = in.duration_s();
  out.output.timeseries_interval = in.output().timeseries_interval_s();
  out.output.trajectory_interval = in.output().trajectory_interval_s();
  out.output.contacts = !in.output().has_contacts() || in.output().contacts();
  out.limit_force = in.contact_model().limit_force();
  out.rolling_resistance = in.contact_model().rolling_resistance();
  out.neighbor_skin = in.neighbor_skin_m();
  out.max_speed = in.max_speed_m_s();
  if (Status s = ValidateScene(out); !s.ok()) return s;
  if (auto dt = ChooseTimeStep(out); !dt.ok()) return dt.status();
  return out;
}

StatusOr<SceneDescription> LoadSceneFile(const std::string& path, std::string* json_out) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return NotFound(path + ": cannot open the scene file (missing or unreadable)");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  const std::string json = buffer.str();
  auto proto = ParseSceneJson(json);
  if (!proto.ok()) return Status(proto.status().code(), path + ": " + proto.status().message());
  auto scene = SceneFromProto(proto.value());
  if (!scene.ok()) return Status(scene.status().code(), path + ": " + scene.status().message());
  if (json_out) *json_out = json;
  return scene;
}

}  // namespace graindem::jobs
