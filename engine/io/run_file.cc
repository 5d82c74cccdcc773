#include "engine/io/durable_file.h"
#include "engine/io/run_file.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <system_error>
#include <vector>

#include "engine/analysis/particle_contacts.h"
#include "engine/io/h5.h"
#include "engine/io/xdmf.h"

namespace graindem {

RunFileMetadata RunMetadataFor(const SceneDescription& scene, const TimeStepChoice& dt,
                               const std::string& scene_json) {
  RunFileMetadata meta;
  meta.scene_json = scene_json;
  meta.rayleigh_time = dt.rayleigh_time;
  meta.rayleigh_fraction = dt.fraction;
  meta.time_step_rule = dt.Describe();
  meta.body_clump_type.assign(scene.spheres.size(), -1);
  for (const ClumpSpec& c : scene.clumps) meta.body_clump_type.push_back(c.type);
  for (const ClumpType& t : scene.clump_types) meta.clump_type_names.push_back(t.name);
  return meta;
}

struct RunFileWriter::Impl {
  std::string path, tmp_path;
  H5::H5File file;
  bool open = false;
  Index n_bodies = 0, n_walls = 0;
  // /timeseries
  h5::GrowingDataset ts_time, ts_step, ts_ke_trans, ts_ke_rot, ts_contacts, ts_wall_force,
      ts_wall_position;
  // /trajectory
  h5::GrowingDataset tr_time, tr_step, tr_position, tr_velocity, tr_omega, tr_orientation;
  // For viewers (docs/visualisation.md): rotation vectors, wall quads, member spheres of clumps.
  h5::GrowingDataset tr_rotation_vector, tr_wall_corner, tr_member_position, tr_member_velocity;
  bool member_frames = false;
  // /contacts
  h5::GrowingDataset c_offset, c_i, c_j, c_body_i, c_body_j, c_point, c_normal, c_overlap, c_fn,
      c_ft, c_segment, c_segment_index, c_mobilisation;
  std::int64_t contacts_written = 0;
  bool offsets_started = false;
};

namespace {

template <class F>
Status Guard(F&& f, const std::string& what) {
  try {
    f();
  } catch (const H5::Exception& e) {
    return {StatusCode::kInternal, what + ": HDF5 error: " + e.getDetailMsg()};
  } catch (const std::exception& e) {
    return {StatusCode::kInternal, what + ": " + e.what()};
  }
  return Status::Ok();
}

}  // namespace

RunFileWriter::RunFileWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

RunFileWriter::~RunFileWriter() { Abandon(); }

StatusOr<std::unique_ptr<RunFileWriter>> RunFileWriter::Create(const std::string& path,
                                                               const World& world,
                                                               const RunFileMetadata& meta) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return InvalidArgument("output: folder '" + dir.string() + "' does not exist");
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->tmp_path = path + ".tmp";
  impl->n_bodies = world.bodies().size();
  impl->n_walls = static_cast<Index>(world.walls().size());
  H5::Exception::dontPrint();
  Status s = Guard(
      [&] {
        Impl& m = *impl;
        // The 1.8 file format stores attributes above 64 KiB (a large scene's scene_json) in
        // dense storage; the default (earliest) format refuses them.
        H5::FileAccPropList access;
        access.setLibverBounds(H5F_LIBVER_V18, H5F_LIBVER_LATEST);
        m.file = H5::H5File(m.tmp_path, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
        m.open = true;
        H5::Group root = m.file.openGroup("/");
        h5::WriteAttribute(root, "format", std::string(kRunFileFormat));
        h5::WriteAttribute(root, "format_version", std::int64_t{1});
        h5::WriteAttribute(root, "units", std::string("SI (m, kg, s, N, J, rad)"));
        h5::WriteAttribute(root, "time_step_s", world.time_step());
        h5::WriteAttribute(root, "rayleigh_time_s", meta.rayleigh_time);
        h5::WriteAttribute(root, "rayleigh_fraction", meta.rayleigh_fraction);
        h5::WriteAttribute(root, "time_step_rule", meta.time_step_rule);
        h5::WriteAttribute(root, "neighbor_skin_m", world.settings().neighbor_skin);
        h5::WriteAttribute(root, "kernel", world.kernel_name());
        h5::WriteAttribute(root, "scene_json", meta.scene_json);

        const Index nb = m.n_bodies;
        const hsize_t nbh = static_cast<hsize_t>(nb);
        H5::Group bodies = m.file.createGroup("/bodies");
        std::vector<double> radius(nbh), mass(nbh), volume(nbh);
        std::vector<std::int64_t> material(nbh), clump_type(nbh, -1);
        const auto& members = world.members();
        for (Index b = 0; b < nb; ++b) {
          const Index first = world.bodies().first_member[b];
          // Radius of the sphere about the centre of mass that encloses every member.
          double reach = 0.0;
          for (Index k = first; k < world.bodies().first_member[b + 1]; ++k) {
            reach = std::max(reach, members.offset[k].norm() + members.radius[k]);
          }
          radius[b] = reach;
          mass[b] = world.bodies().mass[b];
          volume[b] = world.bodies().volume[b];
          material[b] = members.material[first];
          if (static_cast<size_t>(b) < meta.body_clump_type.size()) clump_type[b] = meta.body_clump_type[b];
        }
        h5::WriteDataset(bodies, "radius_m", H5::PredType::NATIVE_DOUBLE, {nbh}, radius.data(),
                         "m (bounding radius about the centre of mass)");
        h5::WriteDataset(bodies, "mass_kg", H5::PredType::NATIVE_DOUBLE, {nbh}, mass.data(), "kg");
        h5::WriteDataset(bodies, "volume_m3", H5::PredType::NATIVE_DOUBLE, {nbh}, volume.data(), "m^3");
        h5::WriteDataset(bodies, "clump_type", H5::PredType::NATIVE_INT64, {nbh}, clump_type.data(),
                         "-1 = plain sphere");
        std::string type_names;
        for (const std::string& t : meta.clump_type_names) type_names += (type_names.empty() ? "" : ",") + t;
        h5::WriteAttribute(bodies, "clump_type_names", type_names);

        H5::Group mg = m.file.createGroup("/members");
        const hsize_t nm = static_cast<hsize_t>(members.size());
        std::vector<std::int64_t> member_body(members.body.begin(), members.body.end());
        h5::WriteDataset(mg, "body", H5::PredType::NATIVE_INT64, {nm}, member_body.data(), "");
        h5::WriteDataset(mg, "radius_m", H5::PredType::NATIVE_DOUBLE, {nm}, members.radius.data(), "m");
        h5::WriteDataset(mg, "offset_m", H5::PredType::NATIVE_DOUBLE, {nm, 3}, members.offset.data(),
                         "m, principal body frame");
        h5::WriteDataset(bodies, "material", H5::PredType::NATIVE_INT64, {nbh}, material.data(), "");
        // Point connectivity 0..n-1 and per-member template, for viewers (XDMF sidecar).
        std::vector<std::int64_t> point_index(std::max(nm, nbh)), member_template(nm);
        for (size_t k = 0; k < point_index.size(); ++k)
          point_index[k] = static_cast<std::int64_t>(k);
        for (size_t k = 0; k < nm; ++k)
          member_template[k] = clump_type[static_cast<size_t>(members.body[k])];
        h5::WriteDataset(mg, "point_index", H5::PredType::NATIVE_INT64, {nm}, point_index.data(),
                         "0..M-1, point connectivity for viewers");
        h5::WriteDataset(mg, "template", H5::PredType::NATIVE_INT64, {nm}, member_template.data(),
                         "clump type of the member's body, -1 = plain sphere");
        h5::WriteDataset(bodies, "point_index", H5::PredType::NATIVE_INT64, {nbh},
                         point_index.data(), "0..N-1, point connectivity for viewers");
        m.member_frames = world.has_clumps();
        std::vector<double> inertia(nbh * 3);
        for (Index b = 0; b < nb; ++b) {
          for (int k = 0; k < 3; ++k) inertia[static_cast<size_t>(b * 3 + k)] = world.bodies().inertia[b][k];
        }
        h5::WriteDataset(bodies, "principal_inertia_kg_m2", H5::PredType::NATIVE_DOUBLE, {nbh, 3},
                         inertia.data(), "kg m^2");

        H5::Group walls = m.file.createGroup("/walls");
        std::string names;
        for (const Wall& w : world.walls()) names += (names.empty() ? "" : ",") + w.name;
        h5::WriteAttribute(walls, "names", names);
        const hsize_t nw = static_cast<hsize_t>(m.n_walls);
        std::vector<double> normal(nw * 3);
        std::vector<std::int64_t> kind(nw);
        for (size_t w = 0; w < nw; ++w) {
          for (int k = 0; k < 3; ++k) normal[w * 3 + static_cast<size_t>(k)] = world.walls()[w].normal[k];
          kind[w] = world.walls()[w].kind == WallKind::kPlane ? 0 : 1;
        }
        h5::WriteDataset(walls, "normal", H5::PredType::NATIVE_DOUBLE, {nw, 3}, normal.data(), "");
        h5::WriteDataset(walls, "kind", H5::PredType::NATIVE_INT64, {nw}, kind.data(),
                         "0 = plane, 1 = plate");
        std::vector<std::int64_t> quad(4 * nw);
        for (size_t k = 0; k < quad.size(); ++k) quad[k] = static_cast<std::int64_t>(k);
        h5::WriteDataset(walls, "quad_index", H5::PredType::NATIVE_INT64, {nw, 4}, quad.data(),
                         "corner connectivity of /trajectory/wall_corner_m, for viewers");

        const auto D = H5::PredType::NATIVE_DOUBLE;
        const auto I = H5::PredType::NATIVE_INT64;
        H5::Group ts = m.file.createGroup("/timeseries");
        m.ts_time = h5::GrowingDataset(ts, "time_s", D, {}, "s");
        m.ts_step = h5::GrowingDataset(ts, "step", I, {}, "");
        m.ts_ke_trans = h5::GrowingDataset(ts, "kinetic_energy_translational_J", D, {}, "J");
        m.ts_ke_rot = h5::GrowingDataset(ts, "kinetic_energy_rotational_J", D, {}, "J");
        m.ts_contacts = h5::GrowingDataset(ts, "contact_count", I, {}, "");
        m.ts_wall_force = h5::GrowingDataset(ts, "wall_force_N", D, {nw, 3}, "N");
        m.ts_wall_position = h5::GrowingDataset(ts, "wall_position_m", D, {nw, 3}, "m");

        H5::Group tr = m.file.createGroup("/trajectory");
        m.tr_time = h5::GrowingDataset(tr, "time_s", D, {}, "s");
        m.tr_step = h5::GrowingDataset(tr, "step", I, {}, "");
        m.tr_position = h5::GrowingDataset(tr, "position_m", D, {nbh, 3}, "m");
        m.tr_velocity = h5::GrowingDataset(tr, "velocity_m_s", D, {nbh, 3}, "m/s");
        m.tr_omega = h5::GrowingDataset(tr, "angular_velocity_rad_s", D, {nbh, 3}, "rad/s");
        m.tr_orientation = h5::GrowingDataset(tr, "orientation_wxyz", D, {nbh, 4}, "");
        m.tr_rotation_vector = h5::GrowingDataset(tr, "rotation_vector_rad", D, {nbh, 3},
                                                  "rad, axis times angle of orientation_wxyz");
        m.tr_wall_corner = h5::GrowingDataset(
            tr, "wall_corner_m", D, {nw, 4, 3},
            "m, quad corners (planes: over the frame's bounding box of the spheres)");
        if (m.member_frames) {
          m.tr_member_position = h5::GrowingDataset(tr, "member_position_m", D, {nm, 3}, "m");
          m.tr_member_velocity = h5::GrowingDataset(tr, "member_velocity_m_s", D, {nm, 3}, "m/s");
        }

        H5::Group c = m.file.createGroup("/contacts");
        m.c_offset = h5::GrowingDataset(c, "frame_offset", I, {}, "");
        m.c_i = h5::GrowingDataset(c, "sphere_i", I, {}, "");
        m.c_j = h5::GrowingDataset(c, "sphere_j", I, {}, "-1 - wall index for wall contacts");
        m.c_body_i = h5::GrowingDataset(c, "body_i", I, {}, "");
        m.c_body_j = h5::GrowingDataset(c, "body_j", I, {}, "-1 for wall contacts");
        m.c_point = h5::GrowingDataset(c, "point_m", D, {3}, "m");
        m.c_normal = h5::GrowingDataset(c, "normal", D, {3}, "unit, from j to i");
        m.c_overlap = h5::GrowingDataset(c, "overlap_m", D, {}, "m");
        m.c_fn = h5::GrowingDataset(c, "normal_force_N", D, {}, "N");
        m.c_ft = h5::GrowingDataset(c, "tangential_force_N", D, {3}, "N");
        m.c_segment = h5::GrowingDataset(
            c, "segment_m", D, {2, 3},
            "m, centre of body_i, then centre of body_j or the wall contact point");
        m.c_segment_index = h5::GrowingDataset(c, "segment_index", I, {2},
                                               "2k, 2k+1 for the k-th contact of its frame");
        m.c_mobilisation = h5::GrowingDataset(c, "mobilisation", D, {},
                                              "1, I_m = |f_t| / (mu f_n), 0 where f_n <= 0");
      },
      "output '" + path + "'");
  if (!s.ok()) {
    std::filesystem::remove(impl->tmp_path, ec);
    return s;
  }
  return std::unique_ptr<RunFileWriter>(new RunFileWriter(std::move(impl)));
}

Status RunFileWriter::AppendTimeSeries(const World& world) {
  return Guard(
      [&] {
        Impl& m = *impl_;
        const double t = world.time();
        const std::int64_t step = world.step_count();
        const double ke_t = world.TranslationalKineticEnergy();
        const double ke_r = world.RotationalKineticEnergy();
        std::int64_t contacts = 0;
        for (const ContactRecord& c : world.Contacts()) contacts += (c.overlap > 0.0);
        m.ts_time.Append(&t, 1);
        m.ts_step.Append(&step, 1);
        m.ts_ke_trans.Append(&ke_t, 1);
        m.ts_ke_rot.Append(&ke_r, 1);
        m.ts_contacts.Append(&contacts, 1);
        std::vector<double> wf, wp;
        for (size_t w = 0; w < world.walls().size(); ++w) {
          for (int k = 0; k < 3; ++k) {
            wf.push_back(world.wall_forces()[w][k]);
            wp.push_back(world.walls()[w].point[k]);
          }
        }
        m.ts_wall_force.Append(wf.data(), 1);
        m.ts_wall_position.Append(wp.data(), 1);
      },
      "writing time series");
}

Status RunFileWriter::AppendFrame(const World& world, bool with_contacts) {
  return Guard(
      [&] {
        Impl& m = *impl_;
        const double t = world.time();
        const std::int64_t step = world.step_count();
        m.tr_time.Append(&t, 1);
        m.tr_step.Append(&step, 1);
        const auto& b = world.bodies();
        static_assert(sizeof(Vec3) == 3 * sizeof(double));
        m.tr_position.Append(b.position.data(), 1);
        m.tr_velocity.Append(b.velocity.data(), 1);
        m.tr_omega.Append(b.angular_velocity.data(), 1);
        std::vector<double> q(static_cast<size_t>(b.size()) * 4);
        for (Index i = 0; i < b.size(); ++i) {
          const Quat& o = b.orientation[i];
          q[static_cast<size_t>(4 * i)] = o.w();
          q[static_cast<size_t>(4 * i + 1)] = o.x();
          q[static_cast<size_t>(4 * i + 2)] = o.y();
          q[static_cast<size_t>(4 * i + 3)] = o.z();
        }
        m.tr_orientation.Append(q.data(), 1);
        std::vector<double> rv;
        rv.reserve(static_cast<size_t>(b.size()) * 3);
        for (Index i = 0; i < b.size(); ++i) {
          const Vec3 r = RotationVector(b.orientation[i]);
          rv.insert(rv.end(), {r.x(), r.y(), r.z()});
        }
        m.tr_rotation_vector.Append(rv.data(), 1);
        // Planes are drawn over the frame's bounding box of the member spheres (a function of
        // the state only, so a resumed run writes the same corners).
        Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
        const MemberSpheres& all = world.members();
        for (Index k = 0; k < all.size(); ++k) {
          const Index body = all.body[static_cast<size_t>(k)];
          const Vec3 x = b.position[body] + b.orientation[body].toRotationMatrix() * all.offset[k];
          lo = lo.cwiseMin(x - Vec3::Constant(all.radius[k]));
          hi = hi.cwiseMax(x + Vec3::Constant(all.radius[k]));
        }
        if (all.size() == 0) lo = Vec3::Zero(), hi = Vec3::Ones();
        std::vector<double> corners;
        for (const Wall& w : world.walls()) {
          for (const Vec3& x : WallQuadCorners(w, lo, hi)) {
            corners.insert(corners.end(), {x.x(), x.y(), x.z()});
          }
        }
        m.tr_wall_corner.Append(corners.data(), 1);
        if (m.member_frames) {
          const MemberSpheres& ms = world.members();
          std::vector<double> mp, mv;
          mp.reserve(static_cast<size_t>(ms.size()) * 3);
          mv.reserve(static_cast<size_t>(ms.size()) * 3);
          for (Index k = 0; k < ms.size(); ++k) {
            const Index body = ms.body[static_cast<size_t>(k)];
            const Vec3 r = b.orientation[body].toRotationMatrix() * ms.offset[k];
            const Vec3 x = b.position[body] + r;
            const Vec3 v = b.velocity[body] + b.angular_velocity[body].cross(r);
            mp.insert(mp.end(), {x.x(), x.y(), x.z()});
            mv.insert(mv.end(), {v.x(), v.y(), v.z()});
          }
          m.tr_member_position.Append(mp.data(), 1);
          m.tr_member_velocity.Append(mv.data(), 1);
        }
        if (!m.offsets_started) {
          const std::int64_t zero = 0;
          m.c_offset.Append(&zero, 1);
          m.offsets_started = true;
        }
        if (with_contacts) {
          const std::vector<ContactRecord> contacts = world.Contacts();
          const hsize_t n = contacts.size();
          std::vector<std::int64_t> ci(n), cj(n), bi(n), bj(n);
          std::vector<double> point(3 * n), normal(3 * n), overlap(n), fn(n), ft(3 * n);
          std::vector<double> segment(6 * n), mobilisation(n);
          std::vector<std::int64_t> segment_index(2 * n);
          const std::vector<double> mu = ContactFriction(world, contacts);
          for (size_t k = 0; k < n; ++k) {
            const ContactRecord& c = contacts[k];
            ci[k] = c.i;
            cj[k] = c.j;
            bi[k] = c.body_i;
            bj[k] = c.body_j;
            overlap[k] = c.overlap;
            fn[k] = c.normal_force;
            for (int d = 0; d < 3; ++d) {
              point[3 * k + static_cast<size_t>(d)] = c.point[d];
              normal[3 * k + static_cast<size_t>(d)] = c.normal[d];
              ft[3 * k + static_cast<size_t>(d)] = c.tangential_force[d];
              segment[6 * k + static_cast<size_t>(d)] = b.position[c.body_i][d];
              segment[6 * k + 3 + static_cast<size_t>(d)] =
                  c.body_j >= 0 ? b.position[c.body_j][d] : c.point[d];
            }
            segment_index[2 * k] = static_cast<std::int64_t>(2 * k);
            segment_index[2 * k + 1] = static_cast<std::int64_t>(2 * k + 1);
            mobilisation[k] =
                mu[k] > 0.0 && c.normal_force > 0.0
                    ? std::min(1.0, c.tangential_force.norm() / (mu[k] * c.normal_force))
                    : 0.0;
          }
          m.c_i.Append(ci.data(), n);
          m.c_j.Append(cj.data(), n);
          m.c_body_i.Append(bi.data(), n);
          m.c_body_j.Append(bj.data(), n);
          m.c_point.Append(point.data(), n);
          m.c_normal.Append(normal.data(), n);
          m.c_overlap.Append(overlap.data(), n);
          m.c_fn.Append(fn.data(), n);
          m.c_ft.Append(ft.data(), n);
          m.c_segment.Append(segment.data(), n);
          m.c_segment_index.Append(segment_index.data(), n);
          m.c_mobilisation.Append(mobilisation.data(), n);
          m.contacts_written += static_cast<std::int64_t>(n);
        }
        m.c_offset.Append(&m.contacts_written, 1);
      },
      "writing trajectory frame");
}

Status RunFileWriter::Commit(const World& world, double wall_seconds) {
  Status s = Guard(
      [&] {
        Impl& m = *impl_;
        H5::Group root = m.file.openGroup("/");
        h5::WriteAttribute(root, "steps", world.step_count());
        h5::WriteAttribute(root, "simulated_time_s", world.time());
        h5::WriteAttribute(root, "wall_time_s", wall_seconds);
        h5::WriteAttribute(root, "neighbor_rebuilds",
                           static_cast<std::int64_t>(world.neighbors().rebuild_count()));
        m.file.close();
        m.open = false;
      },
      "closing output");
  if (!s.ok()) {
    Abandon();
    return s;
  }
  if (Status moved = RenameDurably(impl_->tmp_path, impl_->path); !moved.ok()) {
    Abandon();
    return {moved.code(), "output: " + moved.message()};
  }
  impl_->tmp_path.clear();
  // The ParaView sidecar points into the finished file (docs/visualisation.md).
  return WriteXdmfSidecar(impl_->path);
}

void RunFileWriter::Abandon() {
  if (!impl_) return;
  if (impl_->open) {
    try {
      impl_->file.close();
    } catch (...) {
    }
    impl_->open = false;
  }
  if (!impl_->tmp_path.empty()) {
    std::error_code ec;
    std::filesystem::remove(impl_->tmp_path, ec);
    impl_->tmp_path.clear();
  }
}

}  // namespace graindem

namespace graindem {
namespace {

std::vector<std::vector<Vec3>> PerWall(const std::vector<double>& flat, size_t samples,
                                       size_t walls) {
  std::vector<std::vector<Vec3>> out(samples, std::vector<Vec3>(walls));
  for (size_t i = 0; i < samples; ++i) {
    for (size_t w = 0; w < walls; ++w) {
      const double* v = &flat[(i * walls + w) * 3];
      out[i][w] = Vec3(v[0], v[1], v[2]);
    }
  }
  return out;
}

}  // namespace

StatusOr<RunFileContents> ReadRunFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return NotFound("run file '" + path + "' does not exist");
  }
  H5::Exception::dontPrint();
  try {
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    const std::string format =
        root.attrExists("format") ? h5::ReadStringAttribute(root, "format") : std::string();
    if (format != kRunFileFormat) {
      return InvalidArgument("run file '" + path + "': format '" + format + "', expected " +
                             kRunFileFormat);
    }
    RunFileContents r;
    r.attributes = h5::ReadScalarAttributes(root);
    r.scene_json = h5::ReadTextAttribute(root, "scene_json");
    r.kernel = h5::ReadTextAttribute(root, "kernel");
    r.time_step_rule = h5::ReadTextAttribute(root, "time_step_rule");
    r.time_step_s = h5::ReadDoubleAttribute(root, "time_step_s");
    r.rayleigh_time_s = h5::ReadDoubleAttribute(root, "rayleigh_time_s");
    r.rayleigh_fraction = h5::ReadDoubleAttribute(root, "rayleigh_fraction");
    r.neighbor_skin_m = h5::ReadDoubleAttribute(root, "neighbor_skin_m");
    r.steps = h5::ReadInt64Attribute(root, "steps");
    r.simulated_time_s = h5::ReadDoubleAttribute(root, "simulated_time_s");
    r.wall_time_s = h5::ReadDoubleAttribute(root, "wall_time_s");
    r.neighbor_rebuilds = h5::ReadInt64Attribute(root, "neighbor_rebuilds");

    RunTimeSeries& ts = r.timeseries;
    ts.time_s = h5::ReadDoubles(file, "/timeseries/time_s");
    ts.step = h5::ReadInt64s(file, "/timeseries/step");
    ts.kinetic_energy_translational_j =
        h5::ReadDoubles(file, "/timeseries/kinetic_energy_translational_J");
    ts.kinetic_energy_rotational_j =
        h5::ReadDoubles(file, "/timeseries/kinetic_energy_rotational_J");
    ts.contact_count = h5::ReadInt64s(file, "/timeseries/contact_count");
    std::vector<hsize_t> dims;
    const std::vector<double> force = h5::ReadDoubles(file, "/timeseries/wall_force_N", &dims);
    const std::vector<double> position = h5::ReadDoubles(file, "/timeseries/wall_position_m");
    const size_t n = ts.time_s.size();
    ts.walls = dims.size() == 3 ? static_cast<size_t>(dims[1]) : 0;
    if (ts.step.size() != n || ts.kinetic_energy_translational_j.size() != n ||
        ts.kinetic_energy_rotational_j.size() != n || ts.contact_count.size() != n ||
        force.size() != n * ts.walls * 3 || position.size() != n * ts.walls * 3) {
      return InvalidArgument("run file '" + path + "': the /timeseries datasets differ in length");
    }
    ts.wall_force_n = PerWall(force, n, ts.walls);
    ts.wall_position_m = PerWall(position, n, ts.walls);

    // Written joined by "," (a name with a comma in it comes back as two).
    const std::string names = h5::ReadTextAttribute(file.openGroup("/walls"), "names");
    if (ts.walls > 0 || !names.empty()) {
      size_t start = 0;
      for (;;) {
        const size_t comma = names.find(',', start);
        r.wall_names.push_back(names.substr(start, comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    }
    return r;
  } catch (const H5::Exception& e) {
    return InvalidArgument("run file '" + path + "': HDF5 error: " + e.getDetailMsg());
  }
}

}  // namespace graindem
