// ParaView sidecars and reports, checked from outside:
//  - every XDMF DataItem (path, shape, number type, hyperslab bounds, connectivity, attribute
//    sizes) is validated against the HDF5 file by tests/report/check_xdmf.py (h5py + xml.etree,
//    a reader other than ours), which also reports the particle count and one contact force;
//  - member-sphere positions written for viewers equal x_body + R(q) · offset computed here;
//  - reports render in headless Chromium with no console errors and every figure loaded, and
//    their data files hold the HDF5 values; the Mohr–Coulomb line of the report is the least-
//    squares line through the campaign's points;
//  - bad input is refused with a clear message and writes nothing.
// Files are tiny (tens to a few hundred spheres) so the whole suite takes seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "engine/io/h5.h"
#include "engine/io/shear_result.h"
#include "engine/io/specimen_file.h"
#include "engine/io/xdmf.h"
#include "engine/scenes/campaign.h"
#include "engine/scenes/direct_shear.h"
#include "tests/scenes/specimen_test_options.h"
#include "tests/support/run_command.h"

namespace graindem {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

const std::string kCli = std::string(GRAINDEM_BINARY_DIR) + "/graindem";
const std::string kChecker = std::string(GRAINDEM_SOURCE_DIR) + "/tests/report/check_xdmf.py";

fs::path FreshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("graindem_report_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// GRAINDEM_REPORT_KEEP=1 keeps the files (to look at the reports) and prints where they are.
void Cleanup(const fs::path& dir) {
  if (std::getenv("GRAINDEM_REPORT_KEEP") != nullptr) {
    std::printf("kept %s\n", dir.c_str());
    return;
  }
  fs::remove_all(dir);
}

bool OnPath(const std::string& tool) {
  return RunCommand("command -v " + tool + " > /dev/null").exit_code == 0;
}

// The Debian python3 (with python3-h5py); a python3 earlier on PATH may lack h5py.
std::string Python() {
  for (const char* p : {"/usr/bin/python3", "python3"}) {
    if (RunCommand(std::string(p) + " -c 'import h5py'").exit_code == 0) return p;
  }
  return {};
}

struct XdmfSummary {
  int grids = 0;
  long particles = -1;
  double force = std::nan("");
  double force_time = std::nan("");
};

double JsonNumber(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+|null)");
  std::smatch m;
  if (!std::regex_search(json, m, re) || m[1] == "null") return std::nan("");
  return std::stod(m[1]);
}

// Runs the independent checker on a sidecar; fails the test with its reasons.
XdmfSummary CheckXdmf(const std::string& xdmf) {
  XdmfSummary s;
  const std::string py = Python();
  EXPECT_FALSE(py.empty()) << "python3 with h5py is needed (Debian: apt-get install python3-h5py)";
  if (py.empty()) return s;
  const auto r = RunCommand(py + " " + kChecker + " " + xdmf);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  s.grids = static_cast<int>(JsonNumber(r.output, "grids"));
  const double p = JsonNumber(r.output, "particles");
  s.particles = std::isnan(p) ? -1 : static_cast<long>(p);
  s.force = JsonNumber(r.output, "force");
  s.force_time = JsonNumber(r.output, "force_grid_time");
  return s;
}

// Columns of a report data file (comment lines and blank lines skipped).
std::vector<std::vector<double>> ReadColumns(const fs::path& file) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> row;
    double v = 0.0;
    while (ss >> v) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

// Loads index.html in headless Chromium; checks no console message and every figure loaded.
void ExpectRendersInChromium(const fs::path& dir, size_t figures) {
  const fs::path index = dir / "index.html";
  ASSERT_TRUE(fs::exists(index));
  const auto r = RunCommand(
      "chromium --headless --no-sandbox --disable-gpu --enable-logging=stderr --v=0 "
      "--user-data-dir=" +
      (dir / ".chromium").string() + " --virtual-time-budget=5000 --dump-dom file://" +
      fs::absolute(index).string());
  fs::remove_all(dir / ".chromium");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find(":CONSOLE"), std::string::npos) << r.output;
  const std::string loaded =
      "data-figures-loaded=\"" + std::to_string(figures) + "/" + std::to_string(figures) + "\"";
  EXPECT_NE(r.output.find(loaded), std::string::npos) << "expected " << loaded << " in\n"
                                                      << r.output;
}

// Every <img> of index.html names a non-empty SVG with its PNG beside it; returns their count.
size_t ExpectFiguresPresent(const fs::path& dir) {
  std::ifstream in(dir / "index.html");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  const std::regex img("<img src=\"([^\"]+)\\.svg\"");
  size_t n = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator();
       ++it) {
    const std::string stem = (*it)[1];
    for (const char* ext : {".svg", ".png"}) {
      const fs::path p = dir / (stem + ext);
      EXPECT_TRUE(fs::exists(p)) << p;
      if (fs::exists(p)) {
        EXPECT_GT(fs::file_size(p), 1000u) << p;
      }
    }
    ++n;
  }
  return n;
}

// Report tests need gnuplot (gnuplot-nox) and chromium; CI installs both.
bool ToolsForReport() { return OnPath("gnuplot") && OnPath("chromium"); }

TEST(Xdmf, SceneRunSidecarValidatesWithAnotherReaderAndReportRenders) {
  const fs::path dir = FreshDir("run");
  const std::string h5 = (dir / "bed.h5").string();
  auto r = RunCommand(kCli + " demo --spheres 60 --duration 0.06 -o " + h5);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(dir / "bed.xdmf")) << "the run writes its sidecar";
  const XdmfSummary s = CheckXdmf((dir / "bed.xdmf").string());
  EXPECT_EQ(s.particles, 60);
  // The last frame with contacts: its first normal force, read straight from /contacts.
  H5::H5File file(h5, H5F_ACC_RDONLY);
  const std::vector<std::int64_t> offset = h5::ReadInt64s(file, "/contacts/frame_offset");
  const std::vector<double> fn = h5::ReadDoubles(file, "/contacts/normal_force_N");
  const std::vector<double> t = h5::ReadDoubles(file, "/trajectory/time_s");
  size_t last = offset.size();
  for (size_t f = 0; f + 1 < offset.size(); ++f) {
    if (offset[f + 1] > offset[f]) last = f;
  }
  ASSERT_LT(last, offset.size()) << "the bed has contacts";
  EXPECT_EQ(s.force, fn[static_cast<size_t>(offset[last])]);
  EXPECT_EQ(s.force_time, t[last]);
  EXPECT_GT(s.force, 0.0);
  // Mobilisation written for viewers: |f_t| / (mu f_n) ≤ 1 with mu = 0.5 of the demo bed's sand.
  const std::vector<double> im = h5::ReadDoubles(file, "/contacts/mobilisation");
  for (double v : im) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  // Time series report: data file = /timeseries values.
  if (!ToolsForReport())
    GTEST_SKIP() << "gnuplot and chromium are needed for the report part (Debian: apt-get install "
                    "gnuplot-nox chromium)";
  const fs::path rep = dir / "report";
  r = RunCommand(kCli + " report " + h5 + " -o " + rep.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("report: " + fs::absolute(rep / "index.html").string()),
            std::string::npos)
      << r.output;
  const auto cols = ReadColumns(rep / "timeseries.dat");
  const std::vector<double> ke =
      h5::ReadDoubles(file, "/timeseries/kinetic_energy_translational_J");
  ASSERT_EQ(cols.size(), ke.size());
  for (size_t i = 0; i < ke.size(); ++i) EXPECT_EQ(cols[i][1], ke[i]);
  const size_t figures = ExpectFiguresPresent(rep);
  EXPECT_EQ(figures, 3u);  // kinetic energy, contacts, wall forces
  ExpectRendersInChromium(rep, figures);
  Cleanup(dir);
}

TEST(Xdmf, ClumpMembersAreAtTheirBodyFramePositions) {
  const fs::path dir = FreshDir("clumps");
  const std::string h5 = (dir / "clumps.h5").string();
  const auto r = RunCommand(kCli + " run --local " + std::string(GRAINDEM_SOURCE_DIR) +
                            "/docs/examples/clump_drop.json -o " + h5);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const XdmfSummary s = CheckXdmf((dir / "clumps.xdmf").string());
  EXPECT_EQ(s.particles, 3);  // a two-sphere dumbbell and one sphere
  H5::H5File file(h5, H5F_ACC_RDONLY);
  std::vector<hsize_t> dims;
  const std::vector<double> mp = h5::ReadDoubles(file, "/trajectory/member_position_m", &dims);
  const std::vector<double> x = h5::ReadDoubles(file, "/trajectory/position_m");
  const std::vector<double> q = h5::ReadDoubles(file, "/trajectory/orientation_wxyz");
  const std::vector<double> rv = h5::ReadDoubles(file, "/trajectory/rotation_vector_rad");
  const std::vector<double> off = h5::ReadDoubles(file, "/members/offset_m");
  const std::vector<std::int64_t> body = h5::ReadInt64s(file, "/members/body");
  ASSERT_EQ(dims.size(), 3u);
  const size_t frames = dims[0], m = dims[1], n = x.size() / (3 * frames);
  for (size_t f = 0; f < frames; ++f) {
    for (size_t k = 0; k < m; ++k) {
      const size_t b = static_cast<size_t>(body[k]);
      const double* qb = &q[(f * n + b) * 4];
      const Quat qq(qb[0], qb[1], qb[2], qb[3]);
      const Vec3 expect = Vec3(x[(f * n + b) * 3], x[(f * n + b) * 3 + 1], x[(f * n + b) * 3 + 2]) +
                          qq.toRotationMatrix() * Vec3(off[3 * k], off[3 * k + 1], off[3 * k + 2]);
      for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(mp[(f * m + k) * 3 + static_cast<size_t>(d)], expect[d], 1e-15);
    }
    // Rotation vector: |r| = 2 acos(|w|), along the quaternion's axis.
    const double* q0 = &q[f * n * 4];
    const Vec3 r0(rv[f * n * 3], rv[f * n * 3 + 1], rv[f * n * 3 + 2]);
    EXPECT_NEAR(r0.norm(), 2.0 * std::acos(std::min(1.0, std::abs(q0[0]))), 1e-9);
    if (r0.norm() > 1e-6) {
      const Vec3 axis = Vec3(q0[1], q0[2], q0[3]) * (q0[0] < 0 ? -1.0 : 1.0);
      EXPECT_NEAR(r0.normalized().dot(axis.normalized()), 1.0, 1e-9);
    }
  }
  Cleanup(dir);
}

DirectShearOptions TinyShear() {
  DirectShearOptions d;
  d.shear_velocity_m_s = 0.05;
  d.rayleigh_fraction = 0.2;
  d.sample_interval_ratio = 0.005;
  d.max_shear_ratio = 0.06;
  d.residual_from_ratio = 0.04;
  d.snapshot_ratios = {0.0, 0.03, 0.06};
  return d;
}

TEST(Xdmf, SpecimenAndShearResultSidecarsValidateAndShearReportRenders) {
  const fs::path dir = FreshDir("shear");
  auto sp = MakeSpecimen(testing::SmallSpecimen(150, 8e-3, 25e-3, 50e3));
  ASSERT_TRUE(sp.ok()) << sp.status().message();
  const std::string specimen = (dir / "specimen.h5").string();
  ASSERT_TRUE(WriteSpecimenFile(specimen, sp.value()).ok());
  XdmfSummary s = CheckXdmf((dir / "specimen.xdmf").string());
  EXPECT_EQ(s.particles, 150);
  EXPECT_EQ(s.grids, 3);  // particles, bodies, walls
  // The six walls are the faces of the box they enclose: every corner lies within it, and each
  // quad lies in its wall's plane.
  {
    H5::H5File file(specimen, H5F_ACC_RDONLY);
    const std::vector<double> c = h5::ReadDoubles(file, "/walls/corner_m");
    ASSERT_EQ(sp->walls.size(), 6u);
    ASSERT_EQ(c.size(), 6u * 4 * 3);
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = -1e9, hi[k] = 1e9;
    for (const Wall& w : sp->walls) {
      for (int k = 0; k < 3; ++k) {
        if (w.normal[k] > 0.5) lo[k] = w.point[k];
        if (w.normal[k] < -0.5) hi[k] = w.point[k];
      }
    }
    EXPECT_NEAR(hi[2] - lo[2], sp->state.height_m, 1e-12);
    for (size_t w = 0; w < 6; ++w) {
      for (size_t q = 0; q < 4; ++q) {
        const Vec3 x(c[(4 * w + q) * 3], c[(4 * w + q) * 3 + 1], c[(4 * w + q) * 3 + 2]);
        EXPECT_NEAR((x - sp->walls[w].point).dot(sp->walls[w].normal), 0.0, 1e-15);
        for (int k = 0; k < 3; ++k) {
          EXPECT_GE(x[k], lo[k] - 1e-15);
          EXPECT_LE(x[k], hi[k] + 1e-15);
        }
      }
    }
  }

  auto r = RunDirectShear(sp.value(), TinyShear());
  ASSERT_TRUE(r.ok()) << r.status().message();
  const std::string shear = (dir / "shear.h5").string();
  ASSERT_TRUE(WriteShearResultFile(shear, r.value()).ok());
  s = CheckXdmf((dir / "shear.xdmf").string());
  // force_chains of the last saved ratio: its first normal force is that of the snapshot.
  const MicroSnapshot* last = nullptr;
  for (const MicroSnapshot& m : r->snapshots) {
    if (m.label != "peak") last = &m;
  }
  ASSERT_NE(last, nullptr);
  ASSERT_FALSE(last->force_chains.empty());
  // The checker reports the last force-chain grid in file order: the peak block follows the
  // temporal collection, so compare with whichever it is.
  const MicroSnapshot& peak = r->snapshots.back();
  EXPECT_TRUE(s.force == peak.force_chains.front().normal_force ||
              s.force == last->force_chains.front().normal_force)
      << s.force;

  if (!ToolsForReport())
    GTEST_SKIP() << "gnuplot and chromium are needed for the report part (Debian: apt-get install "
                    "gnuplot-nox chromium)";
  const fs::path rep = dir / "report";
  const auto cmd = RunCommand(kCli + " report " + shear + " -o " + rep.string());
  ASSERT_EQ(cmd.exit_code, 0) << cmd.output;
  const auto cols = ReadColumns(rep / "series.dat");
  ASSERT_EQ(cols.size(), r->series.size());
  for (size_t i = 0; i < cols.size(); ++i) {
    EXPECT_EQ(cols[i][0], r->series[i].shear_ratio);
    EXPECT_EQ(cols[i][1], r->series[i].shear_stress_pa);
    EXPECT_EQ(cols[i][2], r->series[i].dilation);
  }
  const size_t figures = ExpectFiguresPresent(rep);
  EXPECT_EQ(figures, 5u);  // τ, dilation, mean I_m, rose, I_m at peak
  ExpectRendersInChromium(rep, figures);
  Cleanup(dir);
}

// A campaign of 150 spheres at `stresses`, snapshots at 0 and 6 % (seconds in Release).
CampaignOptions SmallCampaign(std::vector<double> stresses) {
  CampaignOptions c;
  c.specimen = testing::SmallSpecimen(150, 8e-3, 25e-3, 50e3);
  c.shear = TinyShear();
  c.shear.snapshot_ratios = {0.0, 0.06};
  c.normal_stresses_pa = std::move(stresses);
  return c;
}

TEST(Report, CampaignReportHoldsTheFileValuesAndTheLeastSquaresLine) {
  const fs::path dir = FreshDir("campaign");
  const CampaignOptions c = SmallCampaign({30e3, 60e3, 90e3});
  auto res = RunCampaign(c);
  ASSERT_TRUE(res.ok()) << res.status().message();
  const std::string h5 = (dir / "campaign.h5").string();
  ASSERT_TRUE(WriteCampaignFile(h5, res.value()).ok());
  const XdmfSummary s = CheckXdmf((dir / "campaign.xdmf").string());
  EXPECT_EQ(s.grids, 3 * (2 * 2 + 2));  // per test: bodies + chains at 2 ratios, and the peak pair

  if (!ToolsForReport())
    GTEST_SKIP() << "gnuplot and chromium are needed for the report part (Debian: apt-get install "
                    "gnuplot-nox chromium)";
  const fs::path rep = dir / "report";
  const auto cmd = RunCommand(kCli + " report " + h5 + " -o " + rep.string());
  ASSERT_EQ(cmd.exit_code, 0) << cmd.output;
  H5::H5File file(h5, H5F_ACC_RDONLY);
  const std::vector<double> sn = h5::ReadDoubles(file, "/table/normal_stress_pa");
  const std::vector<double> peak = h5::ReadDoubles(file, "/table/peak_shear_stress_pa");
  const auto mc = ReadColumns(rep / "mohr_coulomb.dat");
  ASSERT_EQ(mc.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(mc[k][0], sn[k]);
    EXPECT_EQ(mc[k][1], peak[k]);
  }
  // The peak line drawn is the least-squares line through the three points.
  double mx = 0, my = 0, sxx = 0, sxy = 0;
  for (size_t k = 0; k < 3; ++k) mx += sn[k] / 3, my += peak[k] / 3;
  for (size_t k = 0; k < 3; ++k)
    sxx += (sn[k] - mx) * (sn[k] - mx), sxy += (sn[k] - mx) * (peak[k] - my);
  const double slope = sxy / sxx, intercept = my - slope * mx;
  std::ifstream gp(rep / "report.gp");
  std::stringstream ss;
  ss << gp.rdbuf();
  const std::regex line(
      "\\(([-0-9.eE+]+) \\+ x\\*([-0-9.eE+]+)\\) with lines lw 2 lc rgb '#d62728'");
  std::smatch m;
  const std::string script = ss.str();
  ASSERT_TRUE(std::regex_search(script, m, line));
  EXPECT_NEAR(std::stod(m[2]), slope, 1e-9 * std::abs(slope));
  EXPECT_NEAR(std::stod(m[1]) * 1000, intercept, 1e-6 * std::max(1.0, std::abs(intercept)));
  // Rose data: the first block holds test_0's first snapshot's fractions (each bin twice).
  const std::vector<double> rose =
      h5::ReadDoubles(file, "/tests/test_0/snapshots/ratio_0.000/strong_rose_fraction");
  const auto rc = ReadColumns(rep / "test_0_rose.dat");
  ASSERT_GE(rc.size(), 2 * rose.size());
  for (size_t b = 0; b < rose.size(); ++b) EXPECT_EQ(rc[2 * b][1], rose[b]);
  const size_t figures = ExpectFiguresPresent(rep);
  EXPECT_EQ(figures, 6u + 3u);  // MC, e, τ, dilation, mean I_m, I_m at peak + a rose per test
  ExpectRendersInChromium(rep, figures);
  Cleanup(dir);
}

// `report a.h5 --compare b.h5`: both campaigns' points in one data file, b − a of the fitted
// angles next to the paper's shape effect, both fabrics at peak and at the end; campaigns at
// other normal stresses, or a file that is not a campaign, are refused and write nothing.
TEST(Report, TwoCampaignsSideBySideGiveTheAnglesDifference) {
  const fs::path dir = FreshDir("compare");
  const CampaignOptions c = SmallCampaign({30e3, 60e3});
  const CampaignOptions rough = [&c] {
    CampaignOptions r = c;
    r.shear.friction = 0.8;
    return r;
  }();
  const CampaignOptions other = SmallCampaign({30e3, 90e3});
  const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string(),
                    o = (dir / "o.h5").string();
  for (const auto& [opts, path] : {std::pair{&c, a}, std::pair{&rough, b}, std::pair{&other, o}}) {
    auto res = RunCampaign(*opts);
    ASSERT_TRUE(res.ok()) << res.status().message();
    ASSERT_TRUE(WriteCampaignFile(path, res.value()).ok());
  }
  if (!ToolsForReport())
    GTEST_SKIP() << "gnuplot and chromium are needed for the report part (Debian: apt-get install "
                    "gnuplot-nox chromium)";
  const fs::path rep = dir / "report";
  const auto cmd = RunCommand(kCli + " report " + a + " --compare " + b + " -o " + rep.string());
  ASSERT_EQ(cmd.exit_code, 0) << cmd.output;
  const auto fa = ReadCampaignFile(a), fb = ReadCampaignFile(b);
  ASSERT_TRUE(fa.ok() && fb.ok());
  const auto cols = ReadColumns(rep / "compare_mohr_coulomb.dat");
  ASSERT_EQ(cols.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(cols[k][0], fa->tests[k].normal_stress_pa);
    EXPECT_EQ(cols[k][1], fa->tests[k].shear.result.peak_shear_stress_pa);
    EXPECT_EQ(cols[k][2], fa->tests[k].shear.result.residual_shear_stress_pa);
    EXPECT_EQ(cols[k][3], fb->tests[k].shear.result.peak_shear_stress_pa);
    EXPECT_EQ(cols[k][4], fb->tests[k].shear.result.residual_shear_stress_pa);
  }
  std::ifstream in(rep / "index.html");
  std::stringstream html;
  html << in.rdbuf();
  const std::string page = html.str();
  const double diff = fb->peak_fit.friction_angle_deg - fa->peak_fit.friction_angle_deg;
  EXPECT_GT(diff, 0.0) << "μ = 0.8 against 0.4: the rougher grains are stronger";
  char cell[64];
  std::snprintf(cell, sizeof cell, "<td>%.3g</td>", diff);
  EXPECT_NE(page.find(cell), std::string::npos) << cell;
  EXPECT_NE(page.find("40 → 52 (+12)"), std::string::npos);
  EXPECT_NE(page.find("Strong-contact fabric and friction mobilisation at peak and at the end"),
            std::string::npos);
  ExpectRendersInChromium(rep, ExpectFiguresPresent(rep));

  const fs::path bad = dir / "bad";
  auto r = RunCommand(kCli + " report " + a + " --compare " + o + " -o " + bad.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("same normal stresses"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bad / "index.html"));
  Cleanup(dir);
}

TEST(Report, TemplateGalleryShowsEveryTemplateWithItsSpheres) {
  if (!ToolsForReport())
    GTEST_SKIP() << "gnuplot and chromium are needed for the report tests (Debian: apt-get install "
                    "gnuplot-nox chromium)";
  const fs::path dir = FreshDir("templates");
  const std::string lib = (dir / "lib.h5").string();
  auto r = RunCommand(
      kCli + " templates build " + std::string(GRAINDEM_SOURCE_DIR) +
      "/data/nist-sand-sh/MA106A-1-fine --limit 2 --max-spheres 12 --level 3 --no-progress -o " +
      lib);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCommand(kCli + " xdmf " + lib);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(CheckXdmf((dir / "lib.xdmf").string()).grids, 2);
  const fs::path rep = dir / "report";
  r = RunCommand(kCli + " report " + lib + " -o " + rep.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The clump drawn is the library's: same spheres (x, y, z, r) in the same order.
  H5::H5File file(lib, H5F_ACC_RDONLY);
  const std::string order = h5::ReadStringAttribute(file.openGroup("/templates"), "order");
  const std::string first = order.substr(0, order.find('\n'));
  const std::vector<double> spheres = h5::ReadDoubles(file, "/templates/" + first + "/spheres");
  fs::path dat;
  for (const auto& e : fs::directory_iterator(rep)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("template_0_", 0) == 0 && n.size() > 12 &&
        n.substr(n.size() - 12) == "_spheres.dat")
      dat = e.path();
  }
  ASSERT_FALSE(dat.empty());
  const auto cols = ReadColumns(dat);
  ASSERT_EQ(cols.size() * 4, spheres.size());
  for (size_t k = 0; k < cols.size(); ++k) {
    for (size_t c = 0; c < 4; ++c) EXPECT_EQ(cols[k][c], spheres[4 * k + c]);
  }
  const size_t figures = ExpectFiguresPresent(rep);
  EXPECT_EQ(figures, 2u);
  ExpectRendersInChromium(rep, figures);
  Cleanup(dir);
}

TEST(Report, AJobOnTheServerIsFetchedThenReported) {
  if (!ToolsForReport())
    GTEST_SKIP() << "gnuplot and chromium are needed for the report tests (Debian: apt-get install "
                    "gnuplot-nox chromium)";
  const fs::path dir = FreshDir("server");
  const std::string daemon = std::string(GRAINDEM_BINARY_DIR) + "/graindemd";
  const fs::path port_file = dir / "port";
  const auto start = RunCommand(daemon + " --listen 127.0.0.1:0 --data-dir " +
                                (dir / "data").string() + " --port-file " + port_file.string() +
                                " > " + (dir / "daemon.log").string() + " 2>&1 & echo $!");
  const std::string pid = start.output.substr(0, start.output.find('\n'));
  for (int k = 0; k < 100 && !fs::exists(port_file); ++k) RunCommand("sleep 0.1");
  std::ifstream pf(port_file);
  std::string port;
  pf >> port;
  ASSERT_FALSE(port.empty()) << "graindemd did not start";
  const std::string server = " --server 127.0.0.1:" + port;
  auto r = RunCommand(kCli + " submit " + std::string(GRAINDEM_SOURCE_DIR) +
                      "/docs/examples/oblique_impact.json --job-id report-test --watch" + server);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const fs::path rep = dir / "report";
  r = RunCommand(kCli + " report jobs/report-test -o " + rep.string() + server);
  RunCommand("kill " + pid);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Downloaded (SHA-256 verified) next to the report, with its sidecar; the report is of it.
  EXPECT_NE(r.output.find("verified"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(rep / "report-test.h5"));
  EXPECT_TRUE(fs::exists(rep / "report-test.xdmf"));
  EXPECT_NE(r.output.find("report: " + fs::absolute(rep / "index.html").string()),
            std::string::npos)
      << r.output;
  H5::H5File file((rep / "report-test.h5").string(), H5F_ACC_RDONLY);
  const auto cols = ReadColumns(rep / "timeseries.dat");
  const std::vector<double> t = h5::ReadDoubles(file, "/timeseries/time_s");
  ASSERT_EQ(cols.size(), t.size());
  EXPECT_EQ(cols.back()[0], t.back());
  ExpectRendersInChromium(rep, ExpectFiguresPresent(rep));
  Cleanup(dir);
}

TEST(Report, BadInputIsRefusedAndWritesNothing) {
  const fs::path dir = FreshDir("bad");
  auto r = RunCommand(kCli + " report " + (dir / "missing.h5").string() + " -o " +
                      (dir / "out").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("missing.h5"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "index.html"));
  // An HDF5 file that is not a graindem file.
  { H5::H5File f((dir / "other.h5").string(), H5F_ACC_TRUNC); }
  if (OnPath("gnuplot")) {
    r = RunCommand(kCli + " report " + (dir / "other.h5").string() + " -o " +
                   (dir / "out").string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("not a graindem result file"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out" / "index.html"));
  }
  r = RunCommand(kCli + " xdmf " + (dir / "other.h5").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "other.xdmf"));
  r = RunCommand(kCli + " xdmf " + (dir / "missing.h5").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  Cleanup(dir);
}

}  // namespace
}  // namespace graindem
