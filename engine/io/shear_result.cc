#include "engine/io/durable_file.h"
#include "engine/io/shear_result.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "engine/io/h5.h"
#include "engine/io/xdmf.h"

namespace graindem {
namespace {

const H5::PredType& D() { return H5::PredType::NATIVE_DOUBLE; }
const H5::PredType& I() { return H5::PredType::NATIVE_INT64; }

template <class F>
void Column(H5::Group& g, const std::string& name, const std::vector<ShearSample>& series, F f,
            const std::string& units) {
  std::vector<double> v;
  v.reserve(series.size());
  for (const ShearSample& s : series) v.push_back(f(s));
  h5::WriteDataset(g, name, D(), {v.size()}, v.data(), units);
}

void WriteVector(H5::Group& g, const std::string& name, const std::vector<double>& v,
                 const std::string& units) {
  h5::WriteDataset(g, name, D(), {v.size()}, v.data(), units);
}

void WriteFabric(H5::Group& g, const std::string& prefix, const Fabric& f) {
  h5::WriteDataset(g, prefix + "tensor", D(), {3, 3}, f.tensor.data(), "phi_ij = <n_i n_j>");
  const double dir[3] = {f.principal_direction.x(), f.principal_direction.y(),
                         f.principal_direction.z()};
  h5::WriteDataset(g, prefix + "principal_direction", D(), {3}, dir, "unit");
  h5::WriteAttribute(g, prefix + "anisotropy", f.anisotropy);
  h5::WriteAttribute(g, prefix + "anisotropy_shear_plane", f.anisotropy_shear_plane);
  h5::WriteAttribute(g, prefix + "principal_angle_shear_plane_deg",
                     f.principal_angle_shear_plane_deg);
  h5::WriteAttribute(g, prefix + "count", f.count);
}

void WriteSnapshot(H5::Group& parent, const MicroSnapshot& m, double friction) {
  H5::Group g = parent.createGroup(m.label);
  h5::WriteAttribute(g, "shear_ratio", m.shear_ratio);
  h5::WriteAttribute(g, "shear_stress_pa", m.shear_stress_pa);
  h5::WriteAttribute(g, "contacts", m.contacts);
  h5::WriteAttribute(g, "strong_contacts", m.strong_contacts);
  h5::WriteAttribute(g, "strong_threshold_n", m.strong_threshold_n);
  WriteFabric(g, "strong_fabric_", m.strong_fabric);
  WriteFabric(g, "fabric_", m.fabric);
  WriteVector(g, "strong_rose_fraction", m.strong_rose.fraction,
              "share per bin of theta = atan2(n_z, n_x) mod 180 deg");
  WriteVector(g, "strong_rose_mean_force_n", m.strong_rose.mean_force, "N");
  h5::WriteAttribute(g, "rose_bin_width_deg", m.strong_rose.bin_width_deg);
  WriteVector(g, "mobilisation_probability", m.mobilisation.probability,
              "share per bin of I_m over [0, 1]");
  WriteVector(g, "mobilisation_density", m.mobilisation.density, "1 (probability density)");
  h5::WriteAttribute(g, "mobilisation_mean", m.mobilisation.mean);
  h5::WriteAttribute(g, "sliding_fraction", m.mobilisation.sliding_fraction);
  if (m.force_chains.empty()) return;
  H5::Group c = g.createGroup("force_chains");
  const size_t n = m.force_chains.size();
  std::vector<double> point(3 * n), normal(3 * n), fn(n), ft(3 * n);
  std::vector<std::int64_t> bi(n), bj(n), strong(n);
  for (size_t k = 0; k < n; ++k) {
    const ContactRecord& r = m.force_chains[k];
    for (int d = 0; d < 3; ++d) {
      point[3 * k + static_cast<size_t>(d)] = r.point[d];
      normal[3 * k + static_cast<size_t>(d)] = r.normal[d];
      ft[3 * k + static_cast<size_t>(d)] = r.tangential_force[d];
    }
    fn[k] = r.normal_force;
    bi[k] = r.body_i;
    bj[k] = r.body_j;
    strong[k] = k < m.strong.size() ? m.strong[k] : 0;
  }
  h5::WriteDataset(c, "point_m", D(), {n, 3}, point.data(), "m");
  h5::WriteDataset(c, "normal", D(), {n, 3}, normal.data(), "unit, from body_j to body_i");
  h5::WriteDataset(c, "normal_force_n", D(), {n}, fn.data(), "N");
  h5::WriteDataset(c, "tangential_force_n", D(), {n, 3}, ft.data(), "N, on body_i");
  h5::WriteDataset(c, "body_i", I(), {n}, bi.data(), "");
  h5::WriteDataset(c, "body_j", I(), {n}, bj.data(), "");
  h5::WriteDataset(c, "strong", I(), {n}, strong.data(), "1 = top strong_fraction by normal force");
  std::vector<double> pos;
  for (const Vec3& x : m.body_positions) pos.insert(pos.end(), {x.x(), x.y(), x.z()});
  h5::WriteDataset(c, "body_position_m", D(), {m.body_positions.size(), 3}, pos.data(), "m");
  // For viewers (XDMF sidecar, docs/visualisation.md): each contact as the segment between the
  // two body centres, its point connectivity, and its friction mobilisation.
  std::vector<double> segment(6 * n), mobilisation(n);
  std::vector<std::int64_t> segment_index(2 * n);
  const size_t nb = m.body_positions.size();
  for (size_t k = 0; k < n; ++k) {
    const ContactRecord& r = m.force_chains[k];
    const auto bi_k = static_cast<size_t>(r.body_i);
    const auto bj_k = static_cast<size_t>(r.body_j);
    const Vec3 a = r.body_i >= 0 && bi_k < nb ? m.body_positions[bi_k] : r.point;
    const Vec3 b = r.body_j >= 0 && bj_k < nb ? m.body_positions[bj_k] : r.point;
    for (int d = 0; d < 3; ++d) {
      segment[6 * k + static_cast<size_t>(d)] = a[d];
      segment[6 * k + 3 + static_cast<size_t>(d)] = b[d];
    }
    segment_index[2 * k] = static_cast<std::int64_t>(2 * k);
    segment_index[2 * k + 1] = static_cast<std::int64_t>(2 * k + 1);
    mobilisation[k] = friction > 0.0 && r.normal_force > 0.0
                          ? std::min(1.0, r.tangential_force.norm() / (friction * r.normal_force))
                          : 0.0;
  }
  h5::WriteDataset(c, "segment_m", D(), {n, 2, 3}, segment.data(),
                   "m, centre of body_i, centre of body_j");
  h5::WriteDataset(c, "segment_index", I(), {n, 2}, segment_index.data(),
                   "2k, 2k+1: point connectivity of segment_m, for viewers");
  h5::WriteDataset(c, "mobilisation", D(), {n}, mobilisation.data(),
                   "1, I_m = |f_t| / (mu f_n) with mu = the particle friction");
  std::vector<std::int64_t> body_index(nb);
  for (size_t k = 0; k < nb; ++k) body_index[k] = static_cast<std::int64_t>(k);
  h5::WriteDataset(c, "body_point_index", I(), {nb}, body_index.data(),
                   "0..N-1, point connectivity of body_position_m, for viewers");
}

void WriteShear(H5::Group& root, const ShearResult& r) {
  h5::WriteAttribute(root, "normal_stress_target_pa", r.normal_stress_target_pa);
  h5::WriteAttribute(root, "peak_shear_stress_pa", r.peak_shear_stress_pa);
  h5::WriteAttribute(root, "peak_shear_ratio", r.peak_shear_ratio);
  h5::WriteAttribute(root, "peak_shear_stress_raw_pa", r.peak_shear_stress_raw_pa);
  h5::WriteAttribute(root, "shear_stress_noise_pa", r.shear_stress_noise_pa);
  h5::WriteAttribute(root, "residual_shear_stress_pa", r.residual_shear_stress_pa);
  h5::WriteAttribute(root, "peak_friction_angle_deg", r.peak_friction_angle_deg);
  h5::WriteAttribute(root, "residual_friction_angle_deg", r.residual_friction_angle_deg);
  h5::WriteAttribute(root, "max_dilation", r.max_dilation);
  h5::WriteAttribute(root, "normal_stress_mean_pa", r.normal_stress_mean_pa);
  h5::WriteAttribute(root, "normal_stress_rms_deviation", r.normal_stress_rms_deviation);
  h5::WriteAttribute(root, "normal_stress_max_deviation", r.normal_stress_max_deviation);
  h5::WriteAttribute(root, "initial_void_ratio", r.initial_void_ratio);
  h5::WriteAttribute(root, "bodies", static_cast<std::int64_t>(r.bodies));
  h5::WriteAttribute(root, "escaped_bodies", static_cast<std::int64_t>(r.escaped_bodies));
  h5::WriteAttribute(root, "time_step_s", r.time_step_s);
  h5::WriteAttribute(root, "rayleigh_fraction", r.rayleigh_fraction);
  h5::WriteAttribute(root, "time_step_rule", r.time_step_rule);
  h5::WriteAttribute(root, "steps", r.steps);
  h5::WriteAttribute(root, "wall_time_s", r.wall_seconds);
  const DirectShearOptions& o = r.options;
  h5::WriteAttribute(root, "friction", o.friction);
  h5::WriteAttribute(root, "wall_friction", o.wall_friction);
  h5::WriteAttribute(root, "shear_velocity_m_s", o.shear_velocity_m_s);  // the one used
  // How it was chosen: from an inertial-number ceiling (max_inertial_number > 0) with the
  // height, number-mean diameter and target σn at the start, or as given.
  h5::WriteAttribute(root, "shear_velocity_source",
                     std::string(r.rate.from_inertial_number ? "max_inertial_number"
                                                             : "shear_velocity_m_s"));
  h5::WriteAttribute(root, "max_inertial_number", o.max_inertial_number);
  h5::WriteAttribute(root, "start_inertial_number", r.rate.inertial_number);
  h5::WriteAttribute(root, "start_height_m", r.rate.height_m);
  h5::WriteAttribute(root, "mean_diameter_m", r.rate.mean_diameter_m);
  h5::WriteAttribute(root, "accuracy", o.accuracy.empty() ? std::string("none") : o.accuracy);
  h5::WriteAttribute(root, "max_shear_ratio", o.max_shear_ratio);
  h5::WriteAttribute(root, "peak_window_ratio", o.peak_window_ratio);
  h5::WriteAttribute(root, "moving_half",
                     std::string(o.moving_half == ShearedHalf::kLower ? "lower" : "upper"));
  const char* measure = o.force_measure == ShearForceMeasure::kMovingHalf  ? "moving_half"
                        : o.force_measure == ShearForceMeasure::kFixedHalf ? "fixed_half"
                                                                           : "mean_of_halves";
  h5::WriteAttribute(root, "shear_force_measure", std::string(measure));
  h5::WriteAttribute(root, "shear_area",
                     std::string(o.area == ShearArea::kNominal ? "nominal" : "corrected"));
  h5::WriteAttribute(root, "servo_gain_fraction", o.servo.gain_fraction);
  h5::WriteAttribute(root, "servo_max_speed_m_s", o.servo.max_speed_m_s);
  h5::WriteAttribute(root, "strong_fraction", o.strong_fraction);
  h5::WriteAttribute(root, "residual_from_ratio", o.residual_from_ratio);

  H5::Group s = root.createGroup("series");
  const auto& v = r.series;
  Column(s, "time_s", v, [](const ShearSample& p) { return p.time_s; }, "s");
  Column(s, "shear_ratio", v, [](const ShearSample& p) { return p.shear_ratio; }, "1");
  Column(s, "displacement_m", v, [](const ShearSample& p) { return p.displacement_m; }, "m");
  Column(s, "shear_stress_pa", v, [](const ShearSample& p) { return p.shear_stress_pa; },
         "Pa, chosen measure and area");
  Column(s, "shear_stress_moving_nominal_pa", v,
         [](const ShearSample& p) { return p.shear_stress_moving_nominal_pa; }, "Pa");
  Column(s, "shear_stress_moving_corrected_pa", v,
         [](const ShearSample& p) { return p.shear_stress_moving_corrected_pa; }, "Pa");
  Column(s, "shear_stress_fixed_nominal_pa", v,
         [](const ShearSample& p) { return p.shear_stress_fixed_nominal_pa; }, "Pa");
  Column(s, "normal_stress_pa", v, [](const ShearSample& p) { return p.normal_stress_pa; }, "Pa");
  Column(s, "normal_stress_corrected_pa", v,
         [](const ShearSample& p) { return p.normal_stress_corrected_pa; }, "Pa");
  Column(s, "top_wall_z_m", v, [](const ShearSample& p) { return p.top_wall_z_m; }, "m");
  Column(s, "upper_box_vertical_stress_pa", v,
         [](const ShearSample& p) { return p.upper_box_vertical_stress_pa; }, "Pa");
  Column(s, "volume_change_m3", v, [](const ShearSample& p) { return p.volume_change_m3; }, "m^3");
  Column(s, "dilation", v, [](const ShearSample& p) { return p.dilation; }, "1 (dV/V0)");
  Column(s, "void_ratio", v, [](const ShearSample& p) { return p.void_ratio; }, "1");
  Column(s, "coordination_number", v,
         [](const ShearSample& p) { return p.coordination_number; }, "1");
  Column(s, "mean_mobilisation", v, [](const ShearSample& p) { return p.mean_mobilisation; }, "1");
  Column(s, "inertial_number", v, [](const ShearSample& p) { return p.inertial_number; }, "1");
  Column(s, "kinetic_energy_j", v, [](const ShearSample& p) { return p.kinetic_energy_j; }, "J");
  H5::Group snaps = root.createGroup("snapshots");
  for (const MicroSnapshot& m : r.snapshots) WriteSnapshot(snaps, m, r.options.friction);
}

template <class F>
Status WriteFile(const std::string& path, const char* format, F&& body) {
  const std::string tmp = path + ".tmp";
  H5::Exception::dontPrint();
  try {
    H5::H5File file(tmp, H5F_ACC_TRUNC);
    H5::Group root = file.openGroup("/");
    h5::WriteAttribute(root, "format", std::string(format));
    h5::WriteAttribute(root, "format_version", kShearResultVersion);
    h5::WriteAttribute(root, "units", std::string("SI (m, kg, s, N, Pa); ratios dimensionless"));
    body(file, root);
    file.close();
  } catch (const H5::Exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return Internal("result file '" + path + "': HDF5 error: " + e.getDetailMsg());
  }
  if (Status moved = RenameDurably(tmp, path); !moved.ok()) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return {moved.code(), "result file: " + moved.message()};
  }
  return Status::Ok();
}

void WriteFit(H5::Group& g, const std::string& prefix, const MohrCoulombFit& f) {
  h5::WriteAttribute(g, prefix + "friction_angle_deg", f.friction_angle_deg);
  h5::WriteAttribute(g, prefix + "cohesion_pa", f.cohesion_pa);
  h5::WriteAttribute(g, prefix + "r_squared", f.r_squared);
}

// ---- reading ------------------------------------------------------------------------------------

std::vector<double> ReadVector(const H5::Group& g, const std::string& name) {
  H5::DataSet ds = g.openDataSet(name);
  const auto n = static_cast<size_t>(ds.getSpace().getSimpleExtentNpoints());
  std::vector<double> v(n);
  if (n > 0) ds.read(v.data(), D());
  return v;
}

Vec3 ReadVec3(const H5::Group& g, const std::string& name) {
  const std::vector<double> v = ReadVector(g, name);
  if (v.size() != 3)
    throw std::runtime_error(name + ": expected 3 values, found " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

Fabric ReadFabric(const H5::Group& g, const std::string& prefix) {
  Fabric f;
  const std::vector<double> t = ReadVector(g, prefix + "tensor");
  if (t.size() != 9) throw std::runtime_error(prefix + "tensor: expected 9 values");
  std::copy(t.begin(), t.end(), f.tensor.data());
  f.principal_direction = ReadVec3(g, prefix + "principal_direction");
  f.anisotropy = h5::ReadDoubleAttribute(g, prefix + "anisotropy");
  f.anisotropy_shear_plane = h5::ReadDoubleAttribute(g, prefix + "anisotropy_shear_plane");
  f.principal_angle_shear_plane_deg =
      h5::ReadDoubleAttribute(g, prefix + "principal_angle_shear_plane_deg");
  f.count = h5::ReadInt64Attribute(g, prefix + "count");
  return f;
}

MicroSnapshot ReadSnapshot(const H5::Group& g, const std::string& label) {
  MicroSnapshot m;
  m.label = label;
  m.shear_ratio = h5::ReadDoubleAttribute(g, "shear_ratio");
  m.shear_stress_pa = h5::ReadDoubleAttribute(g, "shear_stress_pa");
  m.contacts = h5::ReadInt64Attribute(g, "contacts");
  m.strong_contacts = h5::ReadInt64Attribute(g, "strong_contacts");
  m.strong_threshold_n = h5::ReadDoubleAttribute(g, "strong_threshold_n");
  m.strong_fabric = ReadFabric(g, "strong_fabric_");
  m.fabric = ReadFabric(g, "fabric_");
  m.strong_rose.fraction = ReadVector(g, "strong_rose_fraction");
  m.strong_rose.mean_force = ReadVector(g, "strong_rose_mean_force_n");
  m.strong_rose.bin_width_deg = h5::ReadDoubleAttribute(g, "rose_bin_width_deg");
  m.mobilisation.probability = ReadVector(g, "mobilisation_probability");
  m.mobilisation.density = ReadVector(g, "mobilisation_density");
  m.mobilisation.mean = h5::ReadDoubleAttribute(g, "mobilisation_mean");
  m.mobilisation.sliding_fraction = h5::ReadDoubleAttribute(g, "sliding_fraction");
  return m;
}

// The series columns in the writer's order, each with its field.
struct SeriesColumn {
  const char* name;
  double ShearSample::*field;
};
constexpr SeriesColumn kSeries[] = {
    {"time_s", &ShearSample::time_s},
    {"shear_ratio", &ShearSample::shear_ratio},
    {"displacement_m", &ShearSample::displacement_m},
    {"shear_stress_pa", &ShearSample::shear_stress_pa},
    {"shear_stress_moving_nominal_pa", &ShearSample::shear_stress_moving_nominal_pa},
    {"shear_stress_moving_corrected_pa", &ShearSample::shear_stress_moving_corrected_pa},
    {"shear_stress_fixed_nominal_pa", &ShearSample::shear_stress_fixed_nominal_pa},
    {"normal_stress_pa", &ShearSample::normal_stress_pa},
    {"normal_stress_corrected_pa", &ShearSample::normal_stress_corrected_pa},
    {"top_wall_z_m", &ShearSample::top_wall_z_m},
    {"upper_box_vertical_stress_pa", &ShearSample::upper_box_vertical_stress_pa},
    {"volume_change_m3", &ShearSample::volume_change_m3},
    {"dilation", &ShearSample::dilation},
    {"void_ratio", &ShearSample::void_ratio},
    {"coordination_number", &ShearSample::coordination_number},
    {"mean_mobilisation", &ShearSample::mean_mobilisation},
    {"inertial_number", &ShearSample::inertial_number},
    {"kinetic_energy_j", &ShearSample::kinetic_energy_j},
};

ShearResultFile ReadShear(const H5::Group& root) {
  ShearResultFile file;
  file.attributes = h5::ReadScalarAttributes(root);
  ShearResult& r = file.result;
  auto num = [&](const char* name) { return h5::ReadDoubleAttribute(root, name); };
  auto text = [&](const char* name) { return h5::ReadTextAttribute(root, name); };
  r.normal_stress_target_pa = num("normal_stress_target_pa");
  r.peak_shear_stress_pa = num("peak_shear_stress_pa");
  r.peak_shear_ratio = num("peak_shear_ratio");
  r.peak_shear_stress_raw_pa = num("peak_shear_stress_raw_pa");
  r.shear_stress_noise_pa = num("shear_stress_noise_pa");
  r.residual_shear_stress_pa = num("residual_shear_stress_pa");
  r.peak_friction_angle_deg = num("peak_friction_angle_deg");
  r.residual_friction_angle_deg = num("residual_friction_angle_deg");
  r.max_dilation = num("max_dilation");
  r.normal_stress_mean_pa = num("normal_stress_mean_pa");
  r.normal_stress_rms_deviation = num("normal_stress_rms_deviation");
  r.normal_stress_max_deviation = num("normal_stress_max_deviation");
  r.initial_void_ratio = num("initial_void_ratio");
  r.bodies = static_cast<Index>(h5::ReadInt64Attribute(root, "bodies"));
  r.escaped_bodies = static_cast<Index>(h5::ReadInt64Attribute(root, "escaped_bodies"));
  r.time_step_s = num("time_step_s");
  r.rayleigh_fraction = num("rayleigh_fraction");
  r.time_step_rule = text("time_step_rule");
  r.steps = h5::ReadInt64Attribute(root, "steps");
  r.wall_seconds = num("wall_time_s");
  DirectShearOptions& o = r.options;
  o.friction = num("friction");
  o.wall_friction = num("wall_friction");
  o.shear_velocity_m_s = num("shear_velocity_m_s");
  r.rate.velocity_m_s = o.shear_velocity_m_s;
  r.rate.from_inertial_number = text("shear_velocity_source") == "max_inertial_number";
  o.max_inertial_number = num("max_inertial_number");
  r.rate.inertial_number = num("start_inertial_number");
  r.rate.height_m = num("start_height_m");
  r.rate.mean_diameter_m = num("mean_diameter_m");
  o.accuracy = text("accuracy");
  if (o.accuracy == "none") o.accuracy.clear();
  o.max_shear_ratio = num("max_shear_ratio");
  o.peak_window_ratio = num("peak_window_ratio");
  o.moving_half = text("moving_half") == "upper" ? ShearedHalf::kUpper : ShearedHalf::kLower;
  const std::string measure = text("shear_force_measure");
  o.force_measure = measure == "fixed_half"       ? ShearForceMeasure::kFixedHalf
                    : measure == "mean_of_halves" ? ShearForceMeasure::kMeanOfHalves
                                                  : ShearForceMeasure::kMovingHalf;
  o.area = text("shear_area") == "corrected" ? ShearArea::kCorrected : ShearArea::kNominal;
  o.servo.gain_fraction = num("servo_gain_fraction");
  o.servo.max_speed_m_s = num("servo_max_speed_m_s");
  o.strong_fraction = num("strong_fraction");
  o.residual_from_ratio = num("residual_from_ratio");

  const H5::Group s = root.openGroup("series");
  for (const SeriesColumn& c : kSeries) {
    const std::vector<double> v = ReadVector(s, c.name);
    if (&c == &kSeries[0]) r.series.resize(v.size());
    if (v.size() != r.series.size()) {
      throw std::runtime_error(std::string("series/") + c.name + ": " + std::to_string(v.size()) +
                               " values, time_s has " + std::to_string(r.series.size()));
    }
    for (size_t k = 0; k < v.size(); ++k) r.series[k].*c.field = v[k];
  }
  const H5::Group snaps = root.openGroup("snapshots");
  for (hsize_t k = 0; k < snaps.getNumObjs(); ++k) {
    const std::string name = snaps.getObjnameByIdx(k);
    r.snapshots.push_back(ReadSnapshot(snaps.openGroup(name), name));
  }
  return file;
}

MohrCoulombFit ReadFit(const H5::Group& g, const std::string& prefix) {
  MohrCoulombFit f;
  f.friction_angle_deg = h5::ReadDoubleAttribute(g, prefix + "friction_angle_deg");
  f.cohesion_pa = h5::ReadDoubleAttribute(g, prefix + "cohesion_pa");
  f.r_squared = h5::ReadDoubleAttribute(g, prefix + "r_squared");
  return f;
}

// Opens `path`, checks its format and reads it with `body`; errors as Status.
template <class T, class F>
StatusOr<T> ReadFile(const std::string& path, const char* format, F&& body) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return NotFound("result file '" + path + "' does not exist");
  }
  H5::Exception::dontPrint();
  try {
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    const std::string found =
        root.attrExists("format") ? h5::ReadStringAttribute(root, "format") : std::string();
    if (found != format) {
      return InvalidArgument("result file '" + path + "': format '" + found + "', expected " +
                             format);
    }
    return body(file, root);
  } catch (const H5::Exception& e) {
    return InvalidArgument("result file '" + path + "': HDF5 error: " + e.getDetailMsg());
  } catch (const std::exception& e) {
    return InvalidArgument("result file '" + path + "': " + e.what());
  }
}

}  // namespace

Status WriteShearResultFile(const std::string& path, const ShearResult& result) {
  Status s = WriteFile(path, kShearResultFormat,
                       [&](H5::H5File&, H5::Group& root) { WriteShear(root, result); });
  return s.ok() ? WriteXdmfSidecar(path) : s;
}

Status WriteCampaignFile(const std::string& path, const CampaignResult& r) {
  Status s = WriteFile(path, kCampaignFormat, [&](H5::H5File& file, H5::Group& root) {
    h5::WriteAttribute(root, "bodies", static_cast<std::int64_t>(r.bodies));
    h5::WriteAttribute(root, "wall_time_s", r.wall_seconds);
    WriteFit(root, "peak_", r.peak_fit);
    WriteFit(root, "residual_", r.residual_fit);
    std::vector<double> sn, peak, res, e0;
    for (const CampaignTest& t : r.tests) {
      sn.push_back(t.normal_stress_pa);
      peak.push_back(t.shear.peak_shear_stress_pa);
      res.push_back(t.shear.residual_shear_stress_pa);
      e0.push_back(t.specimen.void_ratio);
    }
    H5::Group table = file.createGroup("/table");
    WriteVector(table, "normal_stress_pa", sn, "Pa");
    WriteVector(table, "peak_shear_stress_pa", peak, "Pa");
    WriteVector(table, "residual_shear_stress_pa", res, "Pa");
    WriteVector(table, "initial_void_ratio", e0, "1");
    H5::Group tests = file.createGroup("/tests");
    for (size_t k = 0; k < r.tests.size(); ++k) {
      H5::Group g = tests.createGroup("test_" + std::to_string(k));
      h5::WriteAttribute(g, "specimen_void_ratio", r.tests[k].specimen.void_ratio);
      h5::WriteAttribute(g, "specimen_coordination_number", r.tests[k].specimen.coordination.z);
      WriteShear(g, r.tests[k].shear);
    }
  });
  return s.ok() ? WriteXdmfSidecar(path) : s;
}

}  // namespace graindem

namespace graindem {

StatusOr<ShearResultFile> ReadShearResultFile(const std::string& path) {
  return ReadFile<ShearResultFile>(path, kShearResultFormat,
                                   [](H5::H5File&, H5::Group& root) { return ReadShear(root); });
}

StatusOr<CampaignFile> ReadCampaignFile(const std::string& path) {
  return ReadFile<CampaignFile>(path, kCampaignFormat, [](H5::H5File& file, H5::Group& root) {
    CampaignFile c;
    c.attributes = h5::ReadScalarAttributes(root);
    c.bodies = static_cast<Index>(h5::ReadInt64Attribute(root, "bodies"));
    c.wall_seconds = h5::ReadDoubleAttribute(root, "wall_time_s");
    c.peak_fit = ReadFit(root, "peak_");
    c.residual_fit = ReadFit(root, "residual_");
    const std::vector<double> sn = h5::ReadDoubles(file, "/table/normal_stress_pa");
    const H5::Group tests = file.openGroup("/tests");
    if (tests.getNumObjs() != sn.size()) {
      throw std::runtime_error("/tests holds " + std::to_string(tests.getNumObjs()) +
                               " tests, /table " + std::to_string(sn.size()));
    }
    for (size_t k = 0; k < sn.size(); ++k) {
      const H5::Group g = tests.openGroup("test_" + std::to_string(k));
      CampaignFileTest t;
      t.normal_stress_pa = sn[k];
      t.specimen_void_ratio = h5::ReadDoubleAttribute(g, "specimen_void_ratio");
      t.specimen_coordination_number = h5::ReadDoubleAttribute(g, "specimen_coordination_number");
      t.shear = ReadShear(g);
      c.tests.push_back(std::move(t));
    }
    return c;
  });
}

}  // namespace graindem
