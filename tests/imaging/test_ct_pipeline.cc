// The µCT pipeline end to end on a synthetic scan of real sand particles (NIST SH files scaled
// to 1–2 mm): three placed in a touching chain and one apart, voxelised at 32.65 µm with
// partial-volume grey values, blurred and noisy. The pipeline must find exactly these four,
// each volume within 3 %, and SH surfaces whose mean radial distance to the true surface is
// below one voxel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "engine/geometry/icosphere.h"
#include "engine/imaging/ct_pipeline.h"
#include "engine/imaging/phantom.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/sh_mass_properties.h"

namespace graindem::imaging {
namespace {

namespace fs = std::filesystem;

constexpr double kVoxel = 32.65e-6;

struct PlacedParticle {
  PhantomParticle phantom;
  double volume_m3 = 0.0;
  Vec3 centroid_m = Vec3::Zero();
};

struct Scan {
  Grid grid;
  std::vector<PlacedParticle> particles;
  GreyVolume grey;
};

std::vector<fs::path> NistFiles() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(GRAINDEM_SOURCE_DIR) / "data/nist-sand-sh/MA106A-1-fine")) {
    if (e.path().extension() == ".dat") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Particles 0–1–2 touch in a chain along x then y (overlapping by half a voxel, as grains in
// contact merge in a scan); particle 3 sits apart.
Scan MakeScan() {
  const std::vector<fs::path> files = NistFiles();
  const double diameters_mm[4] = {1.8, 1.4, 1.6, 1.1};
  const int picks[4] = {0, 3, 6, 9};
  std::vector<ShSurface> surfaces;
  for (int k = 0; k < 4; ++k) {
    auto s = ReadNistShFile(files.at(static_cast<std::size_t>(picks[k])).string());
    EXPECT_TRUE(s.ok()) << s.status().message();
    const double volume = ShMassProperties(s.value()).volume;
    const double d_eq = std::cbrt(6.0 * volume / std::numbers::pi);
    surfaces.push_back(s->Scaled(diameters_mm[k] * 1e-3 / d_eq));
  }
  std::vector<Vec3> centres(4, Vec3::Zero());
  centres[1] = centres[0] + (TouchingDistance(surfaces[0], surfaces[1], Vec3::UnitX()) - 0.5 * kVoxel) * Vec3::UnitX();
  centres[2] = centres[1] + (TouchingDistance(surfaces[1], surfaces[2], Vec3::UnitY()) - 0.5 * kVoxel) * Vec3::UnitY();
  centres[3] = centres[0] - Vec3(0.0, surfaces[0].BoundingRadius() + surfaces[3].BoundingRadius() + 6 * kVoxel, 0.0);
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (int k = 0; k < 4; ++k) {
    const double r = surfaces[static_cast<std::size_t>(k)].BoundingRadius();
    lo = lo.cwiseMin(centres[static_cast<std::size_t>(k)] - Vec3::Constant(r));
    hi = hi.cwiseMax(centres[static_cast<std::size_t>(k)] + Vec3::Constant(r));
  }
  const double margin = 5 * kVoxel;
  Scan scan;
  scan.grid.voxel_size_m = kVoxel;
  scan.grid.nx = static_cast<std::int64_t>(std::ceil((hi.x() - lo.x() + 2 * margin) / kVoxel));
  scan.grid.ny = static_cast<std::int64_t>(std::ceil((hi.y() - lo.y() + 2 * margin) / kVoxel));
  scan.grid.nz = static_cast<std::int64_t>(std::ceil((hi.z() - lo.z() + 2 * margin) / kVoxel));
  std::vector<PhantomParticle> phantoms;
  for (int k = 0; k < 4; ++k) {
    PlacedParticle p;
    p.phantom.surface = surfaces[static_cast<std::size_t>(k)];
    p.phantom.centre_m = centres[static_cast<std::size_t>(k)] - lo + Vec3::Constant(margin);
    const MassProperties m = ShMassProperties(p.phantom.surface);
    p.volume_m3 = m.volume;
    p.centroid_m = p.phantom.centre_m + m.centroid;
    scan.particles.push_back(p);
    phantoms.push_back(p.phantom);
  }
  PhantomOptions render;
  render.blur_sigma_voxels = 0.8;
  render.noise_sigma = 2500.0;  // contrast 30 000: signal-to-noise 12
  scan.grey = RenderPhantom(scan.grid, phantoms, render);
  return scan;
}

const Scan& TheScan() {
  static const Scan scan = MakeScan();
  return scan;
}

CtPipelineOptions FastOptions() {
  CtPipelineOptions o;
  o.scan_name = "phantom";
  o.shape.mesh_level = 3;
  o.shape.clump_sampling.points_per_replica = 512;
  o.shape.paper_monte_carlo.points_per_replica = 1000;
  return o;
}

// Mean over directions of | |p − c_true| − r_true(p̂) | for the points p of the fitted surface.
double MeanRadialError(const CtParticle& found, const PlacedParticle& truth) {
  const TriangleMesh sphere = MakeUnitIcosphere(3);
  double sum = 0.0;
  for (const Vec3& u : sphere.vertices) {
    const Vec3 q = found.centroid_m + found.surface.Radius(u) * u - truth.phantom.centre_m;
    sum += std::abs(q.norm() - truth.phantom.surface.Radius(q));
  }
  return sum / static_cast<double>(sphere.vertices.size());
}

TEST(CtPipeline, FindsExactlyThePlacedParticlesWithTheirVolumesAndSurfaces) {
  const Scan& scan = TheScan();
  auto result = ExtractTemplates(scan.grey, FastOptions());
  ASSERT_TRUE(result.ok()) << result.status().message();
  const CtReport& report = result->report;
  EXPECT_EQ(report.found, 4);
  EXPECT_EQ(report.discarded_border, 0);
  EXPECT_EQ(report.discarded_small, 0);
  EXPECT_EQ(report.discarded_fit, 0);
  ASSERT_EQ(report.particles.size(), 4u);
  ASSERT_EQ(result->templates.size(), 4u);
  std::vector<int> matched(4, 0);
  for (std::size_t i = 0; i < report.particles.size(); ++i) {
    const CtParticle& p = report.particles[i];
    // The placed particle whose centroid is nearest; it must be within two voxels.
    std::size_t best = 0;
    for (std::size_t k = 1; k < 4; ++k) {
      if ((scan.particles[k].centroid_m - p.centroid_m).norm() < (scan.particles[best].centroid_m - p.centroid_m).norm()) best = k;
    }
    const PlacedParticle& truth = scan.particles[best];
    ++matched[best];
    EXPECT_LT((truth.centroid_m - p.centroid_m).norm(), 2 * kVoxel) << "particle " << i;
    const double voxel_error = p.voxel_volume_m3 / truth.volume_m3 - 1.0;
    const double sh_error = result->templates[i].particle.volume / truth.volume_m3 - 1.0;
    const double radial = MeanRadialError(p, truth);
    std::printf("particle %zu ↔ placed %zu: %lld voxels, voxel volume %+.2f%%, SH volume %+.2f%%, "
                "mean radial error %.3f voxels (%.2f µm), fit RMS %.2f µm\n",
                i, best, static_cast<long long>(p.voxels), 100 * voxel_error, 100 * sh_error, radial / kVoxel,
                radial * 1e6, p.fit_rms_m * 1e6);
    EXPECT_LT(std::abs(voxel_error), 0.03);
    EXPECT_LT(std::abs(sh_error), 0.03);
    EXPECT_LT(radial, kVoxel);
    const std::string& source = result->templates[i].source;
    EXPECT_NE(source.find("ct:phantom label="), std::string::npos) << source;
    EXPECT_NE(source.find("voxel_size_m=3.265e-05 threshold=otsu"), std::string::npos) << source;
    EXPECT_NE(source.find("h_maxima_voxels=3"), std::string::npos) << source;
  }
  EXPECT_EQ(matched, std::vector<int>(4, 1));
}

TEST(CtPipeline, WithoutWatershedTheTouchingChainIsOneParticle) {
  CtPipelineOptions o = FastOptions();
  o.split_touching = false;
  o.build_templates = false;
  o.max_surface_points = 3000;
  auto result = ExtractTemplates(TheScan().grey, o);
  ASSERT_TRUE(result.ok()) << result.status().message();
  // 0–1–2 form one connected grain cluster; 3 is apart. (The cluster is not star-shaped, so
  // its fit may fail, which is itself a sign that touching grains must be split.)
  EXPECT_EQ(result->report.found, 2);
}

TEST(CtPipeline, ParticlesAtTheBorderAndSmallOnesAreDiscarded) {
  const Scan& scan = TheScan();
  // Crop the volume so that particle 3 (the one apart, at the smallest y) is cut by the border.
  GreyVolume cropped;
  cropped.grid = scan.grid;
  const std::int64_t cut_y = static_cast<std::int64_t>(scan.particles[3].centroid_m.y() / kVoxel);
  cropped.grid.ny = scan.grid.ny - cut_y;
  for (std::int64_t z = 0; z < scan.grid.nz; ++z)
    for (std::int64_t y = cut_y; y < scan.grid.ny; ++y)
      for (std::int64_t x = 0; x < scan.grid.nx; ++x) cropped.data.push_back(scan.grey(x, y, z));
  CtPipelineOptions o = FastOptions();
  o.build_templates = false;
  auto result = ExtractTemplates(cropped, o);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_EQ(result->report.found, 4);
  EXPECT_EQ(result->report.discarded_border, 1);
  EXPECT_EQ(result->report.particles.size(), 3u);
  // A size floor above the smallest grain (1.4 mm: V ≈ 1.44 mm³ ≈ 41 000 voxels) but below the
  // others (1.6 mm and up: ≥ 61 000 voxels) removes exactly one more.
  o.min_particle_voxels = 50000;
  auto small = ExtractTemplates(cropped, o);
  ASSERT_TRUE(small.ok()) << small.status().message();
  EXPECT_EQ(small->report.discarded_border, 1);
  EXPECT_EQ(small->report.discarded_small, 1);
  EXPECT_EQ(small->report.particles.size(), 2u);
}

TEST(CtPipeline, BadOptionsAndEmptyScans) {
  const Grid g{20, 20, 20, kVoxel};
  CtPipelineOptions o;
  o.median_radius_voxels = 9;
  auto bad = ExtractTemplates(GreyVolume(g, 5), o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("median_radius_voxels must be in [0, 5]"), std::string::npos);
  o = CtPipelineOptions();
  o.h_maxima_voxels = 0.0;
  EXPECT_EQ(ExtractTemplates(GreyVolume(g, 5), o).status().code(), StatusCode::kInvalidArgument);
  o = CtPipelineOptions();
  auto uniform = ExtractTemplates(GreyVolume(g, 5), o);
  EXPECT_EQ(uniform.status().code(), StatusCode::kFailedPrecondition);
  o.otsu = false;
  o.threshold_level = 6;
  auto nothing = ExtractTemplates(GreyVolume(g, 5), o);
  ASSERT_FALSE(nothing.ok());
  EXPECT_NE(nothing.status().message().find("no solid voxel at or above grey level 6"), std::string::npos);
  EXPECT_EQ(ExtractTemplates(GreyVolume(), CtPipelineOptions()).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace graindem::imaging
