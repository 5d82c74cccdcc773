// `graindem templates from-ct` run as a user would: a synthetic scan of two touching spheres
// and one cut by the border, in each input format; the printed counts, the library written,
// and bad input refused with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "engine/imaging/phantom.h"
#include "engine/imaging/volume_io.h"
#include "engine/io/template_library.h"
#include "tests/support/run_command.h"

namespace graindem::imaging {
namespace {

namespace fs = std::filesystem;
using graindem::testing::RunCommand;

const std::string kCli = std::string(GRAINDEM_BINARY_DIR) + "/graindem";
constexpr double kVoxel = 32.65e-6;

ShSurface Sphere(double radius) {
  Eigen::VectorXd c(1);
  c[0] = radius * std::sqrt(4.0 * std::numbers::pi);  // Y00 = 1/√(4π)
  return ShSurface::Create(0, c).value();
}

class FromCt : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(GRAINDEM_BINARY_DIR) / "tests-tmp" /
           ("from_ct_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Spheres of radius 0.4 mm (12.3 voxels) touching at x = 37.5 voxels; a third cut by y = 0.
    const Grid g{76, 44, 40, kVoxel};
    const double r = 0.4e-3;
    std::vector<PhantomParticle> p(3);
    p[0] = {Sphere(r), Vec3(25.0, 24.0, 20.0) * kVoxel};
    p[1] = {Sphere(r), p[0].centre_m + Vec3(2 * r - 0.5 * kVoxel, 0, 0)};
    p[2] = {Sphere(r), Vec3(64.0, 3.0, 20.0) * kVoxel};
    PhantomOptions render;
    render.blur_sigma_voxels = 0.8;
    render.noise_sigma = 2500.0;
    volume_ = RenderPhantom(g, p, render);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  GreyVolume volume_;
};

TEST_F(FromCt, FindsTheTwoTouchingSpheresAndDiscardsTheCutOne) {
  ASSERT_TRUE(WriteTiffVolume(Path("scan.tif"), volume_, 16).ok());
  const auto r = RunCommand(kCli + " templates from-ct " + Path("scan.tif") +
                            " --voxel-size 32.65e-6 --threshold otsu --degree 8 --level 3 -o " + Path("lib.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("particles found: 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("discarded: 1 touching the volume border, 0 below 500 voxels"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wrote 2 templates"), std::string::npos) << r.output;
  // Piped, the progress is plain lines.
  EXPECT_NE(r.output.find("%] watershed\n"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
  auto lib = ReadTemplateLibrary(Path("lib.h5"));
  ASSERT_TRUE(lib.ok()) << lib.status().message();
  ASSERT_EQ(lib->size(), 2u);
  const double sphere_volume = 4.0 / 3.0 * std::numbers::pi * std::pow(0.4e-3, 3);
  for (const ShapeTemplate& t : lib.value()) {
    EXPECT_EQ(t.name.rfind("scan-", 0), 0u) << t.name;
    EXPECT_NE(t.source.find("ct:scan.tif label="), std::string::npos) << t.source;
    EXPECT_NE(t.source.find("threshold=otsu"), std::string::npos) << t.source;
    EXPECT_NEAR(t.particle.volume / sphere_volume, 1.0, 0.03) << t.name;
  }
  EXPECT_FALSE(fs::exists(Path("lib.h5.tmp")));
}

TEST_F(FromCt, RawAndHdf5InputsCarryTheirVoxelSize) {
  ASSERT_TRUE(WriteRawVolume(Path("scan.hdr"), "scan.raw", volume_, 16).ok());
  ASSERT_TRUE(WriteHdf5Volume(Path("scan.h5"), "ct/grey", volume_, 16).ok());
  const auto raw = RunCommand(kCli + " templates from-ct " + Path("scan.hdr") +
                              " --degree 8 --level 3 --no-progress -o " + Path("raw.h5"));
  ASSERT_EQ(raw.exit_code, 0) << raw.output;
  EXPECT_NE(raw.output.find("voxel 32.65 µm"), std::string::npos) << raw.output;
  EXPECT_NE(raw.output.find("wrote 2 templates"), std::string::npos);
  EXPECT_EQ(raw.output.find("%]"), std::string::npos);  // --no-progress
  const auto h5 = RunCommand(kCli + " templates from-ct " + Path("scan.h5") +
                             " --dataset ct/grey --degree 8 --level 3 --threshold 25000 -o " + Path("h5.h5"));
  ASSERT_EQ(h5.exit_code, 0) << h5.output;
  EXPECT_NE(h5.output.find("threshold: given, grey level 25000"), std::string::npos) << h5.output;
}

TEST_F(FromCt, BadInputIsRefusedAndNothingIsWritten) {
  ASSERT_TRUE(WriteRawVolume(Path("scan.hdr"), "scan.raw", volume_, 16).ok());
  fs::resize_file(Path("scan.raw"), fs::file_size(Path("scan.raw")) - 100);
  auto r = RunCommand(kCli + " templates from-ct " + Path("scan.hdr") + " -o " + Path("lib.h5"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("truncated file?"), std::string::npos) << r.output;
  ASSERT_TRUE(WriteTiffVolume(Path("scan.tif"), volume_, 16).ok());
  r = RunCommand(kCli + " templates from-ct " + Path("scan.tif") + " --voxel-size 32.65e-6 --max-voxels 1000 -o " +
                 Path("lib.h5"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("above the limit of 1000 voxels"), std::string::npos) << r.output;
  r = RunCommand(kCli + " templates from-ct " + Path("scan.tif") + " -o " + Path("lib.h5"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--voxel-size"), std::string::npos) << r.output;
  r = RunCommand(kCli + " templates from-ct " + Path("scan.tif") + " --voxel-size 32.65e-6 --threshold 70000 -o " +
                 Path("lib.h5"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--threshold must be `otsu` or a grey value in [0, 65535]"), std::string::npos) << r.output;
  // Every particle below the size floor.
  r = RunCommand(kCli + " templates from-ct " + Path("scan.tif") + " --voxel-size 32.65e-6 --min-voxels 100000 -o " +
                 Path("lib.h5"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no particle left: 3 found, 1 touched the border, 2 below 100000 voxels"), std::string::npos)
      << r.output;
  r = RunCommand(kCli + " templates from-ct " + Path("missing.tif") + " --voxel-size 32.65e-6 -o " + Path("lib.h5"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_FALSE(fs::exists(Path("lib.h5")));
  EXPECT_FALSE(fs::exists(Path("lib.h5.tmp")));
}

}  // namespace
}  // namespace graindem::imaging
