// Round trips of the result files: each reader beside its writer (engine/io) gives back every
// field the writer records, bit for bit, and refuses files of another kind by name.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "engine/io/file_info.h"
#include "engine/io/run_file.h"
#include "engine/io/shear_result.h"
#include "tests/engine/test_util.h"

namespace graindem {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("graindem_io_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Distinct, non-round values so that a field read into the wrong place shows.
struct Values {
  double next = 0.0;
  double operator()() { return next += 0.1234567891; }
};

Fabric MakeFabric(Values& v) {
  Fabric f;
  f.count = static_cast<std::int64_t>(v() * 100);
  for (int k = 0; k < 9; ++k) f.tensor.data()[k] = v();
  f.principal_direction = Vec3(v(), v(), v());
  f.anisotropy = v();
  f.anisotropy_shear_plane = v();
  f.principal_angle_shear_plane_deg = v();
  return f;
}

MicroSnapshot MakeSnapshot(Values& v, const std::string& label) {
  MicroSnapshot m;
  m.label = label;
  m.shear_ratio = v();
  m.shear_stress_pa = v();
  m.contacts = static_cast<std::int64_t>(v() * 1000);
  m.strong_contacts = static_cast<std::int64_t>(v() * 100);
  m.strong_threshold_n = v();
  m.strong_fabric = MakeFabric(v);
  m.fabric = MakeFabric(v);
  for (int b = 0; b < 4; ++b) {
    m.strong_rose.fraction.push_back(v());
    m.strong_rose.mean_force.push_back(v());
  }
  m.strong_rose.bin_width_deg = 45.0;
  for (int b = 0; b < 3; ++b) {
    m.mobilisation.probability.push_back(v());
    m.mobilisation.density.push_back(v());
  }
  m.mobilisation.mean = v();
  m.mobilisation.sliding_fraction = v();
  // One contact between two bodies (written for viewers; not read back).
  ContactRecord c;
  c.body_i = 0;
  c.body_j = 1;
  c.point = Vec3(v(), v(), v());
  c.normal = Vec3(0, 0, 1);
  c.normal_force = v();
  c.tangential_force = Vec3(v(), 0, 0);
  m.force_chains = {c};
  m.strong = {1};
  m.body_positions = {Vec3(v(), v(), v()), Vec3(v(), v(), v())};
  return m;
}

ShearResult MakeShearResult(double start) {
  Values v{start};
  ShearResult r;
  for (int k = 0; k < 3; ++k) {
    ShearSample s;
    for (double* f :
         {&s.time_s, &s.shear_ratio, &s.displacement_m, &s.shear_stress_pa,
          &s.shear_stress_moving_nominal_pa, &s.shear_stress_moving_corrected_pa,
          &s.shear_stress_fixed_nominal_pa, &s.normal_stress_pa, &s.normal_stress_corrected_pa,
          &s.upper_box_vertical_stress_pa, &s.top_wall_z_m, &s.volume_change_m3, &s.dilation,
          &s.void_ratio, &s.coordination_number, &s.mean_mobilisation, &s.inertial_number,
          &s.kinetic_energy_j}) {
      *f = v();
    }
    r.series.push_back(s);
  }
  // In the order of their names, as the file lists them.
  r.snapshots = {MakeSnapshot(v, "peak"), MakeSnapshot(v, "ratio_0.000")};
  for (double* f :
       {&r.normal_stress_target_pa, &r.peak_shear_stress_pa, &r.peak_shear_ratio,
        &r.peak_shear_stress_raw_pa, &r.shear_stress_noise_pa, &r.residual_shear_stress_pa,
        &r.peak_friction_angle_deg, &r.residual_friction_angle_deg, &r.max_dilation,
        &r.normal_stress_mean_pa, &r.normal_stress_rms_deviation, &r.normal_stress_max_deviation,
        &r.initial_void_ratio, &r.time_step_s, &r.rayleigh_fraction, &r.wall_seconds,
        &r.rate.inertial_number, &r.rate.height_m, &r.rate.mean_diameter_m}) {
    *f = v();
  }
  r.bodies = 2;
  r.escaped_bodies = 1;
  r.time_step_rule = "dt = 0.1 t_R (Rayleigh)";
  r.steps = 123456;
  r.rate.from_inertial_number = true;
  DirectShearOptions& o = r.options;
  for (double* f : {&o.friction, &o.wall_friction, &o.shear_velocity_m_s, &o.max_inertial_number,
                    &o.max_shear_ratio, &o.peak_window_ratio, &o.servo.gain_fraction,
                    &o.servo.max_speed_m_s, &o.strong_fraction, &o.residual_from_ratio}) {
    *f = v();
  }
  r.rate.velocity_m_s = o.shear_velocity_m_s;  // RunDirectShear sets the option to the one used
  o.accuracy = "accurate";
  o.moving_half = ShearedHalf::kUpper;
  o.force_measure = ShearForceMeasure::kMeanOfHalves;
  o.area = ShearArea::kCorrected;
  return r;
}

void ExpectSameFabric(const Fabric& a, const Fabric& b) {
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.tensor, b.tensor);
  EXPECT_EQ(a.principal_direction, b.principal_direction);
  EXPECT_EQ(a.anisotropy, b.anisotropy);
  EXPECT_EQ(a.anisotropy_shear_plane, b.anisotropy_shear_plane);
  EXPECT_EQ(a.principal_angle_shear_plane_deg, b.principal_angle_shear_plane_deg);
}

// Every field the shear result file holds (shear_result.h lists those it does not).
void ExpectSameShear(const ShearResult& a, const ShearResult& b) {
  ASSERT_EQ(a.series.size(), b.series.size());
  for (size_t k = 0; k < a.series.size(); ++k) {
    const ShearSample &x = a.series[k], &y = b.series[k];
    EXPECT_EQ(x.time_s, y.time_s);
    EXPECT_EQ(x.shear_ratio, y.shear_ratio);
    EXPECT_EQ(x.displacement_m, y.displacement_m);
    EXPECT_EQ(x.shear_stress_pa, y.shear_stress_pa);
    EXPECT_EQ(x.shear_stress_moving_nominal_pa, y.shear_stress_moving_nominal_pa);
    EXPECT_EQ(x.shear_stress_moving_corrected_pa, y.shear_stress_moving_corrected_pa);
    EXPECT_EQ(x.shear_stress_fixed_nominal_pa, y.shear_stress_fixed_nominal_pa);
    EXPECT_EQ(x.normal_stress_pa, y.normal_stress_pa);
    EXPECT_EQ(x.normal_stress_corrected_pa, y.normal_stress_corrected_pa);
    EXPECT_EQ(x.upper_box_vertical_stress_pa, y.upper_box_vertical_stress_pa);
    EXPECT_EQ(x.top_wall_z_m, y.top_wall_z_m);
    EXPECT_EQ(x.volume_change_m3, y.volume_change_m3);
    EXPECT_EQ(x.dilation, y.dilation);
    EXPECT_EQ(x.void_ratio, y.void_ratio);
    EXPECT_EQ(x.coordination_number, y.coordination_number);
    EXPECT_EQ(x.mean_mobilisation, y.mean_mobilisation);
    EXPECT_EQ(x.inertial_number, y.inertial_number);
    EXPECT_EQ(x.kinetic_energy_j, y.kinetic_energy_j);
  }
  ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
  for (size_t k = 0; k < a.snapshots.size(); ++k) {
    const MicroSnapshot &x = a.snapshots[k], &y = b.snapshots[k];
    EXPECT_EQ(x.label, y.label);
    EXPECT_EQ(x.shear_ratio, y.shear_ratio);
    EXPECT_EQ(x.shear_stress_pa, y.shear_stress_pa);
    EXPECT_EQ(x.contacts, y.contacts);
    EXPECT_EQ(x.strong_contacts, y.strong_contacts);
    EXPECT_EQ(x.strong_threshold_n, y.strong_threshold_n);
    ExpectSameFabric(x.strong_fabric, y.strong_fabric);
    ExpectSameFabric(x.fabric, y.fabric);
    EXPECT_EQ(x.strong_rose.fraction, y.strong_rose.fraction);
    EXPECT_EQ(x.strong_rose.mean_force, y.strong_rose.mean_force);
    EXPECT_EQ(x.strong_rose.bin_width_deg, y.strong_rose.bin_width_deg);
    EXPECT_EQ(x.mobilisation.probability, y.mobilisation.probability);
    EXPECT_EQ(x.mobilisation.density, y.mobilisation.density);
    EXPECT_EQ(x.mobilisation.mean, y.mobilisation.mean);
    EXPECT_EQ(x.mobilisation.sliding_fraction, y.mobilisation.sliding_fraction);
  }
  EXPECT_EQ(a.normal_stress_target_pa, b.normal_stress_target_pa);
  EXPECT_EQ(a.peak_shear_stress_pa, b.peak_shear_stress_pa);
  EXPECT_EQ(a.peak_shear_ratio, b.peak_shear_ratio);
  EXPECT_EQ(a.peak_shear_stress_raw_pa, b.peak_shear_stress_raw_pa);
  EXPECT_EQ(a.shear_stress_noise_pa, b.shear_stress_noise_pa);
  EXPECT_EQ(a.residual_shear_stress_pa, b.residual_shear_stress_pa);
  EXPECT_EQ(a.peak_friction_angle_deg, b.peak_friction_angle_deg);
  EXPECT_EQ(a.residual_friction_angle_deg, b.residual_friction_angle_deg);
  EXPECT_EQ(a.max_dilation, b.max_dilation);
  EXPECT_EQ(a.normal_stress_mean_pa, b.normal_stress_mean_pa);
  EXPECT_EQ(a.normal_stress_rms_deviation, b.normal_stress_rms_deviation);
  EXPECT_EQ(a.normal_stress_max_deviation, b.normal_stress_max_deviation);
  EXPECT_EQ(a.initial_void_ratio, b.initial_void_ratio);
  EXPECT_EQ(a.bodies, b.bodies);
  EXPECT_EQ(a.escaped_bodies, b.escaped_bodies);
  EXPECT_EQ(a.time_step_s, b.time_step_s);
  EXPECT_EQ(a.rayleigh_fraction, b.rayleigh_fraction);
  EXPECT_EQ(a.time_step_rule, b.time_step_rule);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.wall_seconds, b.wall_seconds);
  EXPECT_EQ(a.rate.velocity_m_s, b.rate.velocity_m_s);
  EXPECT_EQ(a.rate.height_m, b.rate.height_m);
  EXPECT_EQ(a.rate.mean_diameter_m, b.rate.mean_diameter_m);
  EXPECT_EQ(a.rate.inertial_number, b.rate.inertial_number);
  EXPECT_EQ(a.rate.from_inertial_number, b.rate.from_inertial_number);
  const DirectShearOptions &x = a.options, &y = b.options;
  EXPECT_EQ(x.friction, y.friction);
  EXPECT_EQ(x.wall_friction, y.wall_friction);
  EXPECT_EQ(x.shear_velocity_m_s, y.shear_velocity_m_s);
  EXPECT_EQ(x.max_inertial_number, y.max_inertial_number);
  EXPECT_EQ(x.accuracy, y.accuracy);
  EXPECT_EQ(x.max_shear_ratio, y.max_shear_ratio);
  EXPECT_EQ(x.peak_window_ratio, y.peak_window_ratio);
  EXPECT_EQ(x.moving_half, y.moving_half);
  EXPECT_EQ(x.force_measure, y.force_measure);
  EXPECT_EQ(x.area, y.area);
  EXPECT_EQ(x.servo.gain_fraction, y.servo.gain_fraction);
  EXPECT_EQ(x.servo.max_speed_m_s, y.servo.max_speed_m_s);
  EXPECT_EQ(x.strong_fraction, y.strong_fraction);
  EXPECT_EQ(x.residual_from_ratio, y.residual_from_ratio);
}

const FileAttribute* Find(const FileAttributes& list, const std::string& name) {
  for (const FileAttribute& a : list) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

TEST(ShearResultFile, ReadsBackEveryFieldItWrote) {
  const fs::path dir = FreshDir("shear");
  const std::string path = (dir / "shear.h5").string();
  const ShearResult written = MakeShearResult(1.0);
  ASSERT_TRUE(WriteShearResultFile(path, written).ok());
  const auto read = ReadShearResultFile(path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  ExpectSameShear(written, read->result);
  // The listing holds the root's scalar attributes with their types.
  const FileAttribute* format = Find(read->attributes, "format");
  ASSERT_NE(format, nullptr);
  EXPECT_EQ(std::get<std::string>(format->value), kShearResultFormat);
  const FileAttribute* steps = Find(read->attributes, "steps");
  ASSERT_NE(steps, nullptr);
  EXPECT_EQ(std::get<std::int64_t>(steps->value), written.steps);
  const FileAttribute* friction = Find(read->attributes, "friction");
  ASSERT_NE(friction, nullptr);
  EXPECT_EQ(std::get<double>(friction->value), written.options.friction);
  EXPECT_EQ(ReadFileFormat(path).value(), kShearResultFormat);
  fs::remove_all(dir);
}

TEST(ShearResultFile, NoPresetAndTheOtherConventionsReadBack) {
  const fs::path dir = FreshDir("shear_preset");
  const std::string path = (dir / "shear.h5").string();
  ShearResult written = MakeShearResult(2.0);
  written.options.accuracy.clear();  // stored as "none"
  written.rate.from_inertial_number = false;
  written.options.moving_half = ShearedHalf::kLower;
  written.options.force_measure = ShearForceMeasure::kFixedHalf;
  written.options.area = ShearArea::kNominal;
  ASSERT_TRUE(WriteShearResultFile(path, written).ok());
  const auto read = ReadShearResultFile(path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  ExpectSameShear(written, read->result);
  fs::remove_all(dir);
}

TEST(CampaignFile, ReadsBackEveryTestAndTheFits) {
  const fs::path dir = FreshDir("campaign");
  const std::string path = (dir / "campaign.h5").string();
  CampaignResult written;
  for (int k = 0; k < 2; ++k) {
    CampaignTest t;
    t.normal_stress_pa = 30e3 * (k + 1);
    t.specimen.void_ratio = 0.61 + 0.01 * k;
    t.specimen.coordination.z = 4.3 + 0.1 * k;
    t.shear = MakeShearResult(10.0 * (k + 1));
    written.tests.push_back(t);
  }
  written.peak_fit = {31.5, 1234.5, 0.6128, 0.9876, 2};
  written.residual_fit = {27.25, -321.0, 0.5147, 0.9123, 2};
  written.bodies = 2;
  written.wall_seconds = 12.375;
  ASSERT_TRUE(WriteCampaignFile(path, written).ok());
  const auto read = ReadCampaignFile(path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  const CampaignFile& c = read.value();
  ASSERT_EQ(c.tests.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(c.tests[k].normal_stress_pa, written.tests[k].normal_stress_pa);
    EXPECT_EQ(c.tests[k].specimen_void_ratio, written.tests[k].specimen.void_ratio);
    EXPECT_EQ(c.tests[k].specimen_coordination_number, written.tests[k].specimen.coordination.z);
    ExpectSameShear(written.tests[k].shear, c.tests[k].shear.result);
    EXPECT_NE(Find(c.tests[k].shear.attributes, "specimen_void_ratio"), nullptr);
  }
  for (const auto& [x, y] : {std::pair{&written.peak_fit, &c.peak_fit},
                             std::pair{&written.residual_fit, &c.residual_fit}}) {
    EXPECT_EQ(x->friction_angle_deg, y->friction_angle_deg);
    EXPECT_EQ(x->cohesion_pa, y->cohesion_pa);
    EXPECT_EQ(x->r_squared, y->r_squared);
  }
  EXPECT_EQ(c.bodies, written.bodies);
  EXPECT_EQ(c.wall_seconds, written.wall_seconds);
  EXPECT_EQ(std::get<std::string>(Find(c.attributes, "format")->value), kCampaignFormat);
  // Each reader refuses the other kind, naming what it found.
  const auto as_shear = ReadShearResultFile(path);
  ASSERT_FALSE(as_shear.ok());
  EXPECT_EQ(as_shear.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(as_shear.status().message().find(kCampaignFormat), std::string::npos)
      << as_shear.status().message();
  EXPECT_EQ(ReadRunFile(path).status().code(), StatusCode::kInvalidArgument);
  fs::remove_all(dir);
}

// The time series as the writer saw the world at each sample.
struct Sample {
  double time, ke_t, ke_r;
  std::int64_t step, contacts;
  std::vector<Vec3> force, position;
};

TEST(RunFile, ReadsBackTheTimeSeriesWallsAndTotals) {
  const fs::path dir = FreshDir("run");
  const std::string path = (dir / "run.h5").string();
  WorldSettings ws;
  ws.time_step = 1e-6;
  ws.gravity = Vec3(0, 0, -9.81);
  Wall top = testing::FloorPlane(3e-3);
  top.name = "lid";
  top.normal = -Vec3::UnitZ();
  World world = testing::MakeWorld(
      {testing::PaperMaterial()},
      {{Vec3(0, 0, 0.99e-3), Vec3(0.01, 0, 0), Vec3(0, 5, 0)}, {Vec3(5e-3, 0, 2.01e-3)}},
      {testing::FloorPlane(), top}, ws);
  RunFileMetadata meta;
  meta.scene_json = R"({"name": "two spheres"})";
  meta.rayleigh_time = 1.5e-5;
  meta.rayleigh_fraction = 0.1;
  meta.time_step_rule = "given";
  auto writer = RunFileWriter::Create(path, world, meta);
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  std::vector<Sample> samples;
  for (int k = 0; k < 3; ++k) {
    for (int s = 0; s < 5; ++s) ASSERT_TRUE(world.Step().ok());
    ASSERT_TRUE(writer.value()->AppendTimeSeries(world).ok());
    Sample x{world.time(),
             world.TranslationalKineticEnergy(),
             world.RotationalKineticEnergy(),
             world.step_count(),
             0,
             {},
             {}};
    for (const ContactRecord& c : world.Contacts()) x.contacts += (c.overlap > 0.0);
    for (size_t w = 0; w < world.walls().size(); ++w) {
      x.force.push_back(world.wall_forces()[w]);
      x.position.push_back(world.walls()[w].point);
    }
    samples.push_back(x);
  }
  ASSERT_TRUE(writer.value()->Commit(world, 0.75).ok());
  EXPECT_GT(samples.back().contacts, 0);  // the sphere on the floor touches it

  const auto read = ReadRunFile(path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  const RunFileContents& r = read.value();
  EXPECT_EQ(r.scene_json, meta.scene_json);
  EXPECT_EQ(r.kernel, world.kernel_name());
  EXPECT_EQ(r.time_step_rule, meta.time_step_rule);
  EXPECT_EQ(r.time_step_s, ws.time_step);
  EXPECT_EQ(r.rayleigh_time_s, meta.rayleigh_time);
  EXPECT_EQ(r.rayleigh_fraction, meta.rayleigh_fraction);
  EXPECT_EQ(r.neighbor_skin_m, world.settings().neighbor_skin);
  EXPECT_EQ(r.steps, 15);
  EXPECT_EQ(r.simulated_time_s, world.time());
  EXPECT_EQ(r.wall_time_s, 0.75);
  EXPECT_EQ(r.neighbor_rebuilds, static_cast<std::int64_t>(world.neighbors().rebuild_count()));
  EXPECT_EQ(r.wall_names, (std::vector<std::string>{"floor", "lid"}));
  const RunTimeSeries& ts = r.timeseries;
  EXPECT_EQ(ts.walls, 2u);
  ASSERT_EQ(ts.time_s.size(), samples.size());
  for (size_t k = 0; k < samples.size(); ++k) {
    EXPECT_EQ(ts.time_s[k], samples[k].time);
    EXPECT_EQ(ts.step[k], samples[k].step);
    EXPECT_EQ(ts.kinetic_energy_translational_j[k], samples[k].ke_t);
    EXPECT_EQ(ts.kinetic_energy_rotational_j[k], samples[k].ke_r);
    EXPECT_EQ(ts.contact_count[k], samples[k].contacts);
    EXPECT_EQ(ts.wall_force_n[k], samples[k].force);
    EXPECT_EQ(ts.wall_position_m[k], samples[k].position);
  }
  const FileAttribute* format = Find(r.attributes, "format");
  ASSERT_NE(format, nullptr);
  EXPECT_EQ(std::get<std::string>(format->value), kRunFileFormat);
  EXPECT_EQ(ReadFileFormat(path).value(), kRunFileFormat);
  EXPECT_EQ(ReadShearResultFile(path).status().code(), StatusCode::kInvalidArgument);
  fs::remove_all(dir);
}

TEST(ResultFiles, AMissingFileIsNotFoundAndAForeignOneIsRefused) {
  const fs::path dir = FreshDir("missing");
  const std::string missing = (dir / "missing.h5").string();
  EXPECT_EQ(ReadFileFormat(missing).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(ReadRunFile(missing).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(ReadShearResultFile(missing).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(ReadCampaignFile(missing).status().code(), StatusCode::kNotFound);
  const fs::path text = dir / "text.h5";
  {
    std::FILE* f = std::fopen(text.c_str(), "w");
    std::fputs("not hdf5\n", f);
    std::fclose(f);
  }
  const auto format = ReadFileFormat(text.string());
  ASSERT_FALSE(format.ok());
  EXPECT_EQ(format.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(format.status().message().find("text.h5"), std::string::npos);
  EXPECT_EQ(ReadRunFile(text.string()).status().code(), StatusCode::kInvalidArgument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graindem
