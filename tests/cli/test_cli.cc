// The real `graindem` executable: exit codes, messages, and the result file (real HDF5) — and no
// partial or clobbered file when a run fails.
#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/io/h5.h"
#include "tests/support/run_command.h"
#include "tests/support/test_dir.h"

namespace {

namespace fs = std::filesystem;
const std::string kCli = std::string(GRAINDEM_BINARY_DIR) + "/graindem";
const std::string kExample = std::string(GRAINDEM_SOURCE_DIR) + "/docs/examples/oblique_impact.json";

using Result = graindem::testing::CommandResult;

Result RunCli(const std::string& args) { return graindem::testing::RunCommand(kCli + " " + args); }

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = graindem::testing::FreshTestDir("graindem_cli_");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

// The README's `run --local` of a laboratory job spec: the shipped example (400 spheres, fast
// preset) runs and writes a direct-shear result whose angles and rate are what it prints.
TEST_F(Cli, RunLocalOfTheShearTestExampleWritesADirectShearResult) {
  const std::string out = (dir_ / "shear.h5").string();
  const Result r = RunCli("run --local " + std::string(GRAINDEM_SOURCE_DIR) +
                          "/docs/examples/shear_test_job.json -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("JOB_KIND_SHEAR_TEST: peak friction angle"), std::string::npos) << r.output;
  H5::H5File file(out, H5F_ACC_RDONLY);
  const H5::Group root = file.openGroup("/");
  EXPECT_EQ(graindem::h5::ReadStringAttribute(root, "format"), "graindem.direct_shear");
  EXPECT_EQ(graindem::h5::ReadStringAttribute(root, "accuracy"), "fast");
  // ACCURACY_FAST: the shear velocity puts the sample at the preset's ceiling I = 1e-3.
  EXPECT_NEAR(graindem::h5::ReadDoubleAttribute(root, "start_inertial_number"), 1e-3, 1e-9);
  const double peak = graindem::h5::ReadDoubleAttribute(root, "peak_friction_angle_deg");
  char printed[32];
  std::snprintf(printed, sizeof printed, "peak friction angle %.2f deg", peak);
  EXPECT_NE(r.output.find(printed), std::string::npos) << r.output;
  // A dense frictional sphere sample: the paper's spheres peak at 40°.
  EXPECT_GT(peak, 30.0);
  EXPECT_LT(peak, 50.0);
}

TEST_F(Cli, RunLocalWritesTheDocumentedHdf5Layout) {
  const std::string out = (dir_ / "out.h5").string();
  const Result r = RunCli("run --local " + kExample + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("run: 2 bodies, 1 walls, 100000 steps"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".tmp"));

  H5::H5File file(out, H5F_ACC_RDONLY);
  EXPECT_EQ(graindem::h5::ReadStringAttribute(file.openGroup("/"), "format"), "graindem.run");
  EXPECT_DOUBLE_EQ(graindem::h5::ReadDoubleAttribute(file.openGroup("/"), "time_step_s"), 1e-7);
  std::vector<hsize_t> dims;
  const auto time = graindem::h5::ReadDoubles(file, "/timeseries/time_s", &dims);
  ASSERT_EQ(dims.size(), 1u);
  EXPECT_EQ(time.size(), 1001u);  // t = 0 and every 1e-5 s to 0.01 s
  EXPECT_NEAR(time.back(), 0.01, 1e-12);
  const auto ke = graindem::h5::ReadDoubles(file, "/timeseries/kinetic_energy_translational_J");
  for (double e : ke) ASSERT_TRUE(std::isfinite(e) && e >= 0.0);
  EXPECT_LT(ke.back(), ke.front());  // e = 0.3: the impacts dissipate
  const auto wall_force = graindem::h5::ReadDoubles(file, "/timeseries/wall_force_N", &dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{1001, 1, 3}));
  const auto pos = graindem::h5::ReadDoubles(file, "/trajectory/position_m", &dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{11, 2, 3}));
  EXPECT_DOUBLE_EQ(pos[2], 0.0015);  // body 0 starts at z = 1.5 mm
  const auto offsets = graindem::h5::ReadInt64s(file, "/contacts/frame_offset");
  ASSERT_EQ(offsets.size(), 12u);
  for (size_t k = 1; k < offsets.size(); ++k) EXPECT_GE(offsets[k], offsets[k - 1]);
  EXPECT_EQ(graindem::h5::ReadStringAttribute(file.openDataSet("/trajectory/position_m"), "units"), "m");
  // The input is kept verbatim.
  EXPECT_NE(graindem::h5::ReadStringAttribute(file.openGroup("/"), "scene_json").find("\"restitution\": 0.3"),
            std::string::npos);
}

TEST_F(Cli, BadInputFailsClearlyAndLeavesExistingOutputUntouched) {
  const std::string out = (dir_ / "keep.h5").string();
  std::ofstream(out) << "previous result";
  std::ifstream example(kExample);
  std::string json((std::istreambuf_iterator<char>(example)), std::istreambuf_iterator<char>());

  struct Case {
    std::string json;
    int exit_code;
    std::string message;
  };
  const std::string neg_radius = [&] {
    std::string j = json;
    j.replace(j.find("\"radius_m\": 0.001"), 17, "\"radius_m\": -0.001");
    return j;
  }();
  const std::string unknown = [&] {
    std::string j = json;
    j.replace(j.find("\"duration_s\""), 12, "\"duraton_s\"");
    return j;
  }();
  const std::string bad_nu = [&] {
    std::string j = json;
    j.replace(j.find("0.15"), 4, "0.65");
    return j;
  }();
  for (const Case& c : {Case{neg_radius, 2, "bodies[0].radius_m = -0.001 is outside the allowed range"},
                        Case{unknown, 2, "duraton_s"},
                        Case{bad_nu, 2, "materials[0].poisson_ratio = 0.65"}}) {
    const Result r = RunCli("run --local " + Write("bad.json", c.json) + " -o " + out);
    EXPECT_EQ(r.exit_code, c.exit_code) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
  }
  const Result missing = RunCli("run --local " + (dir_ / "nope.json").string() + " -o " + out);
  EXPECT_EQ(missing.exit_code, 3) << missing.output;
  EXPECT_NE(missing.output.find("nope.json"), std::string::npos);

  std::ifstream kept(out);
  std::string content((std::istreambuf_iterator<char>(kept)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "previous result");
  EXPECT_FALSE(fs::exists(out + ".tmp"));
}

TEST_F(Cli, BlowUpIsReportedAndNoFileIsLeft) {
  std::ifstream example(kExample);
  std::string json((std::istreambuf_iterator<char>(example)), std::istreambuf_iterator<char>());
  // A step of 5e-4 s (≈ 13 Rayleigh times), forced: the impact explodes.
  json.replace(json.find("{\"dt_s\": 1e-7}"), 14, "{\"dt_s\": 5e-4, \"force\": true}");
  json.replace(json.find("\"duration_s\": 0.01"), 18, "\"duration_s\": 0.5");
  const std::string out = (dir_ / "blowup.h5").string();
  const Result r = RunCli("run --local " + Write("blowup.json", json) + " -o " + out);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("numerical blow-up at step"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".tmp"));
}

TEST_F(Cli, LargeSceneKeepsItsJsonVerbatim) {
  // 2000 spheres: ~110 KiB of JSON, above the 64 KiB an HDF5 attribute may hold in the
  // earliest file format (the run used to fail with "H5Acreate2 failed").
  std::string bodies;
  for (int i = 0; i < 2000; ++i) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "%s{\"position_m\": {\"x\": %.4f, \"y\": %.4f, \"z\": %.4f}, "
                  "\"radius_m\": 0.001, \"density_kg_m3\": 2600}",
                  i > 0 ? ", " : "", 0.0025 * (i % 20), 0.0025 * (i / 20 % 10), 0.002 + 0.0025 * (i / 200));
    bodies += b;
  }
  const std::string json =
      "{\"materials\": [{\"name\": \"sand\", \"youngs_modulus_pa\": 5e7, \"poisson_ratio\": 0.15, "
      "\"restitution\": 0.3, \"friction\": 0.4}], \"bodies\": [" + bodies +
      "], \"gravity_m_s2\": {\"z\": -9.81}, \"duration_s\": 1e-4}";
  ASSERT_GT(json.size(), 65536u);
  const std::string out = (dir_ / "large.h5").string();
  const Result r = RunCli("run --local " + Write("large.json", json) + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  H5::H5File file(out, H5F_ACC_RDONLY);
  EXPECT_EQ(graindem::h5::ReadStringAttribute(file.openGroup("/"), "scene_json"), json);
}

TEST_F(Cli, MissingOutputFolderIsAnError) {
  const Result r = RunCli("run --local " + kExample + " -o " + (dir_ / "no/such/dir/out.h5").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
}

}  // namespace
