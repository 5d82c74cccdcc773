#include "engine/io/durable_file.h"
#include "engine/io/specimen_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <system_error>
#include <vector>

#include "engine/io/h5.h"
#include "engine/io/xdmf.h"

namespace graindem {
namespace {

const H5::PredType& D() { return H5::PredType::NATIVE_DOUBLE; }
const H5::PredType& I() { return H5::PredType::NATIVE_INT64; }

std::vector<double> Flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

std::vector<Vec3> Unflatten(const std::vector<double>& d) {
  std::vector<Vec3> out(d.size() / 3);
  for (size_t k = 0; k < out.size(); ++k) out[k] = Vec3(d[3 * k], d[3 * k + 1], d[3 * k + 2]);
  return out;
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

void WriteVec3s(H5::Group& g, const std::string& name, const std::vector<Vec3>& v,
                const std::string& units) {
  const std::vector<double> flat = Flatten(v);
  h5::WriteDataset(g, name, D(), {v.size(), 3}, flat.data(), units);
}

void WriteDoubles(H5::Group& g, const std::string& name, const std::vector<double>& v,
                  const std::string& units) {
  h5::WriteDataset(g, name, D(), {v.size()}, v.data(), units);
}

template <class T>
void WriteIndices(H5::Group& g, const std::string& name, const std::vector<T>& v,
                  const std::string& units) {
  std::vector<std::int64_t> w(v.begin(), v.end());
  h5::WriteDataset(g, name, I(), {w.size()}, w.data(), units);
}

}  // namespace

Status WriteSpecimenFile(const std::string& path, const Specimen& sp) {
  const std::string tmp = path + ".tmp";
  H5::Exception::dontPrint();
  try {
    H5::H5File file(tmp, H5F_ACC_TRUNC);
    H5::Group root = file.openGroup("/");
    h5::WriteAttribute(root, "format", std::string(kSpecimenFileFormat));
    h5::WriteAttribute(root, "format_version", kSpecimenFileVersion);
    h5::WriteAttribute(root, "units", std::string("SI (m, kg, s, N, Pa)"));
    h5::WriteAttribute(root, "box_x_m", sp.box_x_m);
    h5::WriteAttribute(root, "box_y_m", sp.box_y_m);
    h5::WriteAttribute(root, "density_kg_m3", sp.density_kg_m3);
    h5::WriteAttribute(root, "seed", static_cast<std::int64_t>(sp.seed));
    h5::WriteAttribute(root, "target_stress_pa", sp.target_stress_pa);
    h5::WriteAttribute(root, "shape_source", sp.shape_source);
    for (int k = 0; k < 3; ++k) {
      h5::WriteAttribute(root, std::string("gravity_m_s2_") + "xyz"[k], sp.gravity[k]);
    }
    h5::WriteAttribute(root, "time_step_s", sp.run.time_step_s);
    h5::WriteAttribute(root, "rayleigh_time_s", sp.run.rayleigh_time_s);
    h5::WriteAttribute(root, "time_step_rule", sp.run.time_step_rule);
    h5::WriteAttribute(root, "approach_time_s", sp.run.approach_time_s);
    h5::WriteAttribute(root, "servo_time_s", sp.run.servo_time_s);
    h5::WriteAttribute(root, "steps", sp.run.steps);
    h5::WriteAttribute(root, "wall_time_s", sp.run.wall_seconds);

    H5::Group mat = file.createGroup("/material");
    h5::WriteAttribute(mat, "name", sp.material.name);
    h5::WriteAttribute(mat, "youngs_modulus_pa", sp.material.youngs_modulus_pa);
    h5::WriteAttribute(mat, "poisson_ratio", sp.material.poisson_ratio);
    h5::WriteAttribute(mat, "restitution", sp.material.restitution);
    h5::WriteAttribute(mat, "friction", sp.material.friction);
    h5::WriteAttribute(mat, "rolling_friction", sp.material.rolling_friction);

    const Bodies& b = sp.bodies;
    const auto nb = static_cast<size_t>(b.size());
    H5::Group bodies = file.createGroup("/bodies");
    h5::WriteAttribute(bodies, "shape_names", Join(sp.shape_names));
    WriteIndices(bodies, "shape", sp.body_shape, "index into the shape_names attribute");
    WriteVec3s(bodies, "position_m", b.position, "m");
    WriteVec3s(bodies, "velocity_m_s", b.velocity, "m/s");
    WriteVec3s(bodies, "angular_velocity_rad_s", b.angular_velocity, "rad/s");
    std::vector<double> q(4 * nb);
    for (size_t k = 0; k < nb; ++k) {
      const Quat& o = b.orientation[k];
      q[4 * k] = o.w();
      q[4 * k + 1] = o.x();
      q[4 * k + 2] = o.y();
      q[4 * k + 3] = o.z();
    }
    h5::WriteDataset(bodies, "orientation_wxyz", D(), {nb, 4}, q.data(), "body to world");
    WriteDoubles(bodies, "mass_kg", b.mass, "kg");
    WriteVec3s(bodies, "principal_inertia_kg_m2", b.inertia, "kg m^2");
    WriteDoubles(bodies, "volume_m3", sp.body_volume_m3, "m^3");
    WriteIndices(bodies, "first_member", b.first_member, "members of body b: [first_member[b], first_member[b+1])");
    // For viewers (XDMF sidecar, docs/visualisation.md).
    std::vector<Vec3> rotation_vector;
    for (const Quat& o : b.orientation) rotation_vector.push_back(RotationVector(o));
    WriteVec3s(bodies, "rotation_vector_rad", rotation_vector,
               "rad, axis times angle of orientation_wxyz");
    const size_t n_points = std::max(nb, sp.members.body.size());
    std::vector<std::int64_t> point_index(n_points);
    for (size_t k = 0; k < n_points; ++k) point_index[k] = static_cast<std::int64_t>(k);
    h5::WriteDataset(bodies, "point_index", I(), {nb}, point_index.data(),
                     "0..N-1, point connectivity for viewers");

    const MemberSpheres& m = sp.members;
    H5::Group members = file.createGroup("/members");
    WriteIndices(members, "body", m.body, "");
    WriteDoubles(members, "radius_m", m.radius, "m");
    WriteIndices(members, "material", m.material, "");
    WriteVec3s(members, "offset_m", m.offset, "m, body frame");
    std::vector<Vec3> member_position, member_velocity;
    std::vector<std::int64_t> member_shape;
    for (size_t k = 0; k < m.body.size(); ++k) {
      const auto body = static_cast<size_t>(m.body[k]);
      const Vec3 r = b.orientation[body].toRotationMatrix() * m.offset[k];
      member_position.push_back(b.position[body] + r);
      member_velocity.push_back(b.velocity[body] + b.angular_velocity[body].cross(r));
      member_shape.push_back(body < sp.body_shape.size() ? sp.body_shape[body] : -1);
    }
    WriteVec3s(members, "position_m", member_position, "m, world frame");
    WriteVec3s(members, "velocity_m_s", member_velocity, "m/s, world frame (v + omega x r)");
    WriteIndices(members, "shape", member_shape, "shape of the member's body (bodies/shape)");
    h5::WriteDataset(members, "point_index", I(), {m.body.size()}, point_index.data(),
                     "0..M-1, point connectivity for viewers");

    H5::Group walls = file.createGroup("/walls");
    std::vector<std::string> names;
    std::vector<std::int64_t> kind;
    std::vector<Vec3> point, normal, axis_u;
    std::vector<double> half;
    for (const Wall& w : sp.walls) {
      names.push_back(w.name);
      kind.push_back(w.kind == WallKind::kPlane ? 0 : 1);
      point.push_back(w.point);
      normal.push_back(w.normal);
      axis_u.push_back(w.axis_u);
      half.insert(half.end(), {w.half_u, w.half_v});
    }
    h5::WriteAttribute(walls, "names", Join(names));
    h5::WriteDataset(walls, "kind", I(), {kind.size()}, kind.data(), "0 = plane, 1 = plate");
    WriteVec3s(walls, "point_m", point, "m");
    WriteVec3s(walls, "normal", normal, "unit, into the domain for planes");
    WriteVec3s(walls, "axis_u", axis_u, "unit, plates only");
    h5::WriteDataset(walls, "half_size_m", D(), {sp.walls.size(), 2}, half.data(), "m, plates only");
    {
      // Quads for viewers: plates as they are, planes as squares over the specimen box.
      // The box the axis-aligned planes enclose (members' bounding box along open axes).
      Vec3 box_lo = Vec3::Constant(-std::numeric_limits<double>::infinity()), box_hi = -box_lo;
      for (const Wall& w : sp.walls) {
        for (int k = 0; k < 3; ++k) {
          if (w.kind != WallKind::kPlane) continue;
          if (w.normal[k] > 1.0 - 1e-12) box_lo[k] = std::max(box_lo[k], w.point[k]);
          if (w.normal[k] < -1.0 + 1e-12) box_hi[k] = std::min(box_hi[k], w.point[k]);
        }
      }
      Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
      for (size_t k = 0; k < member_position.size(); ++k) {
        lo = lo.cwiseMin(member_position[k] - Vec3::Constant(m.radius[k]));
        hi = hi.cwiseMax(member_position[k] + Vec3::Constant(m.radius[k]));
      }
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(box_lo[k])) box_lo[k] = member_position.empty() ? 0.0 : lo[k];
        if (!std::isfinite(box_hi[k])) box_hi[k] = member_position.empty() ? 1.0 : hi[k];
      }
      std::vector<double> corners;
      std::vector<std::int64_t> quad;
      for (const Wall& w : sp.walls) {
        for (const Vec3& x : WallQuadCorners(w, box_lo, box_hi)) {
          corners.insert(corners.end(), {x.x(), x.y(), x.z()});
          quad.push_back(static_cast<std::int64_t>(quad.size()));
        }
      }
      h5::WriteDataset(walls, "corner_m", D(), {sp.walls.size(), 4, 3}, corners.data(),
                       "m, quad corners (planes: the face of the specimen box)");
      h5::WriteDataset(walls, "quad_index", I(), {sp.walls.size(), 4}, quad.data(),
                       "corner connectivity of corner_m, for viewers");
    }

    const SpecimenState& s = sp.state;
    H5::Group state = file.createGroup("/state");
    h5::WriteAttribute(state, "height_m", s.height_m);
    h5::WriteAttribute(state, "top_stress_pa", s.top_stress_pa);
    h5::WriteAttribute(state, "bottom_stress_pa", s.bottom_stress_pa);
    h5::WriteAttribute(state, "side_stress_x_pa", s.side_stress_x_pa);
    h5::WriteAttribute(state, "side_stress_y_pa", s.side_stress_y_pa);
    h5::WriteAttribute(state, "solid_volume_m3", s.solid_volume_m3);
    h5::WriteAttribute(state, "void_ratio", s.void_ratio);
    h5::WriteAttribute(state, "coordination_number", s.coordination.z);
    h5::WriteAttribute(state, "mechanical_coordination_number", s.coordination.z_mechanical);
    h5::WriteAttribute(state, "contacts", s.coordination.contacts);
    h5::WriteAttribute(state, "rattlers", s.coordination.rattlers);
    h5::WriteAttribute(state, "unbalanced_force_ratio", s.unbalanced_force_ratio);
    h5::WriteAttribute(state, "kinetic_energy_ratio", s.kinetic_energy_ratio);
    h5::WriteAttribute(state, "equilibrium", static_cast<std::int64_t>(s.equilibrium));
    h5::WriteDataset(state, "contact_stress_pa", D(), {3, 3}, s.contact_stress_pa.data(),
                     "Pa, Love-Weber, compression positive");
    file.close();
  } catch (const H5::Exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return Internal("specimen file '" + path + "': HDF5 error: " + e.getDetailMsg());
  }
  if (Status moved = RenameDurably(tmp, path); !moved.ok()) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return {moved.code(), "specimen file: " + moved.message()};
  }
  return WriteXdmfSidecar(path);
}

StatusOr<Specimen> ReadSpecimenFile(const std::string& path) {
  if (!std::filesystem::exists(path)) return NotFound("specimen file '" + path + "' does not exist");
  H5::Exception::dontPrint();
  try {
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    if (h5::ReadStringAttribute(root, "format") != kSpecimenFileFormat) {
      return InvalidArgument("specimen file '" + path + "': not a " + kSpecimenFileFormat + " file");
    }
    Specimen sp;
    sp.box_x_m = h5::ReadDoubleAttribute(root, "box_x_m");
    sp.box_y_m = h5::ReadDoubleAttribute(root, "box_y_m");
    sp.density_kg_m3 = h5::ReadDoubleAttribute(root, "density_kg_m3");
    sp.seed = static_cast<std::uint64_t>(h5::ReadInt64Attribute(root, "seed"));
    sp.target_stress_pa = h5::ReadDoubleAttribute(root, "target_stress_pa");
    sp.shape_source = h5::ReadStringAttribute(root, "shape_source");
    for (int k = 0; k < 3; ++k) {
      sp.gravity[k] = h5::ReadDoubleAttribute(root, std::string("gravity_m_s2_") + "xyz"[k]);
    }
    sp.run.time_step_s = h5::ReadDoubleAttribute(root, "time_step_s");
    sp.run.rayleigh_time_s = h5::ReadDoubleAttribute(root, "rayleigh_time_s");
    if (root.attrExists("time_step_rule")) {
      sp.run.time_step_rule = h5::ReadStringAttribute(root, "time_step_rule");
    }
    sp.run.approach_time_s = h5::ReadDoubleAttribute(root, "approach_time_s");
    sp.run.servo_time_s = h5::ReadDoubleAttribute(root, "servo_time_s");
    sp.run.steps = h5::ReadInt64Attribute(root, "steps");
    sp.run.wall_seconds = h5::ReadDoubleAttribute(root, "wall_time_s");

    H5::Group mat = file.openGroup("/material");
    sp.material.name = h5::ReadStringAttribute(mat, "name");
    sp.material.youngs_modulus_pa = h5::ReadDoubleAttribute(mat, "youngs_modulus_pa");
    sp.material.poisson_ratio = h5::ReadDoubleAttribute(mat, "poisson_ratio");
    sp.material.restitution = h5::ReadDoubleAttribute(mat, "restitution");
    sp.material.friction = h5::ReadDoubleAttribute(mat, "friction");
    sp.material.rolling_friction = h5::ReadDoubleAttribute(mat, "rolling_friction");

    H5::Group bodies = file.openGroup("/bodies");
    sp.shape_names = Split(h5::ReadStringAttribute(bodies, "shape_names"));
    for (std::int64_t v : h5::ReadInt64s(file, "/bodies/shape")) {
      sp.body_shape.push_back(static_cast<Index>(v));
    }
    Bodies& b = sp.bodies;
    b.position = Unflatten(h5::ReadDoubles(file, "/bodies/position_m"));
    b.velocity = Unflatten(h5::ReadDoubles(file, "/bodies/velocity_m_s"));
    b.angular_velocity = Unflatten(h5::ReadDoubles(file, "/bodies/angular_velocity_rad_s"));
    const std::vector<double> q = h5::ReadDoubles(file, "/bodies/orientation_wxyz");
    for (size_t k = 0; k + 3 < q.size(); k += 4) {
      b.orientation.emplace_back(q[k], q[k + 1], q[k + 2], q[k + 3]);
    }
    b.mass = h5::ReadDoubles(file, "/bodies/mass_kg");
    b.inertia = Unflatten(h5::ReadDoubles(file, "/bodies/principal_inertia_kg_m2"));
    for (double m : b.mass) b.inv_mass.push_back(1.0 / m);
    for (const Vec3& in : b.inertia) b.inv_inertia.push_back(in.cwiseInverse());
    b.force.assign(b.position.size(), Vec3::Zero());
    b.torque.assign(b.position.size(), Vec3::Zero());
    for (std::int64_t v : h5::ReadInt64s(file, "/bodies/first_member")) {
      b.first_member.push_back(static_cast<Index>(v));
    }
    sp.body_volume_m3 = h5::ReadDoubles(file, "/bodies/volume_m3");

    MemberSpheres& m = sp.members;
    for (std::int64_t v : h5::ReadInt64s(file, "/members/body")) m.body.push_back(static_cast<Index>(v));
    m.radius = h5::ReadDoubles(file, "/members/radius_m");
    for (std::int64_t v : h5::ReadInt64s(file, "/members/material")) {
      m.material.push_back(static_cast<Index>(v));
    }
    m.offset = Unflatten(h5::ReadDoubles(file, "/members/offset_m"));

    H5::Group walls = file.openGroup("/walls");
    const std::vector<std::string> names = Split(h5::ReadStringAttribute(walls, "names"));
    const std::vector<std::int64_t> kind = h5::ReadInt64s(file, "/walls/kind");
    const std::vector<Vec3> point = Unflatten(h5::ReadDoubles(file, "/walls/point_m"));
    const std::vector<Vec3> normal = Unflatten(h5::ReadDoubles(file, "/walls/normal"));
    const std::vector<Vec3> axis_u = Unflatten(h5::ReadDoubles(file, "/walls/axis_u"));
    const std::vector<double> half = h5::ReadDoubles(file, "/walls/half_size_m");
    for (size_t w = 0; w < kind.size(); ++w) {
      Wall wall;
      wall.name = w < names.size() ? names[w] : std::string();
      wall.kind = kind[w] == 0 ? WallKind::kPlane : WallKind::kPlate;
      wall.point = point[w];
      wall.normal = normal[w];
      wall.axis_u = axis_u[w];
      wall.half_u = half[2 * w];
      wall.half_v = half[2 * w + 1];
      sp.walls.push_back(wall);
    }

    H5::Group state = file.openGroup("/state");
    SpecimenState& s = sp.state;
    s.height_m = h5::ReadDoubleAttribute(state, "height_m");
    s.top_stress_pa = h5::ReadDoubleAttribute(state, "top_stress_pa");
    s.bottom_stress_pa = h5::ReadDoubleAttribute(state, "bottom_stress_pa");
    s.side_stress_x_pa = h5::ReadDoubleAttribute(state, "side_stress_x_pa");
    s.side_stress_y_pa = h5::ReadDoubleAttribute(state, "side_stress_y_pa");
    s.solid_volume_m3 = h5::ReadDoubleAttribute(state, "solid_volume_m3");
    s.void_ratio = h5::ReadDoubleAttribute(state, "void_ratio");
    s.coordination.z = h5::ReadDoubleAttribute(state, "coordination_number");
    s.coordination.z_mechanical = h5::ReadDoubleAttribute(state, "mechanical_coordination_number");
    s.coordination.contacts = h5::ReadInt64Attribute(state, "contacts");
    s.coordination.rattlers = h5::ReadInt64Attribute(state, "rattlers");
    s.unbalanced_force_ratio = h5::ReadDoubleAttribute(state, "unbalanced_force_ratio");
    s.kinetic_energy_ratio = h5::ReadDoubleAttribute(state, "kinetic_energy_ratio");
    s.equilibrium = h5::ReadInt64Attribute(state, "equilibrium") != 0;
    const std::vector<double> cs = h5::ReadDoubles(file, "/state/contact_stress_pa");
    for (int k = 0; k < 9 && k < static_cast<int>(cs.size()); ++k) {
      s.contact_stress_pa.data()[k] = cs[static_cast<size_t>(k)];
    }
    if (b.position.size() != sp.body_volume_m3.size() ||
        b.first_member.size() != b.position.size() + 1 || m.radius.size() != m.body.size()) {
      return Status(StatusCode::kDataLoss, "specimen file '" + path + "': inconsistent array sizes");
    }
    return sp;
  } catch (const H5::Exception& e) {
    return Status(StatusCode::kDataLoss, "specimen file '" + path + "': HDF5 error: " + e.getDetailMsg());
  }
}

}  // namespace graindem
