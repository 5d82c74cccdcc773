// µCT pipeline benchmark: time and peak memory (RSS) of each stage on a synthetic 512³ scan
// (32.65 µm voxels, 16.7 mm cube) of ~100 real sand particles (NIST SH files, 1–2 mm).
//   ./build/bench/bench_imaging [--size 512] [--particles-per-axis 5] [--data DIR] [--no-templates]
// The scan is rendered (partial volume, blur σ = 0.8 voxel, noise σ = 2500 on a contrast of
// 30 000), written as a multi-page 16-bit TIFF and read back, then each pipeline stage runs on
// its own. Peak RSS per stage: /proc/self/clear_refs is reset before the stage and VmHWM read
// after it, so each figure is the resident peak during that stage (including what earlier
// stages still hold). Prints a table.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "engine/imaging/ct_pipeline.h"
#include "engine/imaging/filters.h"
#include "engine/imaging/phantom.h"
#include "engine/imaging/volume_io.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/sh_fit.h"
#include "engine/shape/sh_mass_properties.h"

namespace fs = std::filesystem;
using namespace graindem;
using namespace graindem::imaging;

namespace {

double PeakRssMiB() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

void ResetPeakRss() { std::ofstream("/proc/self/clear_refs") << "5"; }

struct Row {
  std::string stage;
  double seconds, peak_mib;
};

class Stages {
 public:
  template <class F>
  void Run(const std::string& name, F&& f) {
    ResetPeakRss();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows_.push_back({name, s, PeakRssMiB()});
    std::fprintf(stderr, "  %-34s %8.2f s %9.0f MiB\n", name.c_str(), s, rows_.back().peak_mib);
  }
  const std::vector<Row>& rows() const { return rows_; }

 private:
  std::vector<Row> rows_;
};

}  // namespace

int main(int argc, char** argv) {
  std::int64_t size = 512;
  int per_axis = 5;
  bool templates = true;
  std::string data = std::string(GRAINDEM_SOURCE_DIR) + "/data/nist-sand-sh/MA106A-1-fine";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--size" && i + 1 < argc) size = std::stoll(argv[++i]);
    else if (a == "--particles-per-axis" && i + 1 < argc) per_axis = std::stoi(argv[++i]);
    else if (a == "--data" && i + 1 < argc) data = argv[++i];
    else if (a == "--no-templates") templates = false;
    else {
      std::fprintf(stderr, "usage: %s [--size N] [--particles-per-axis K] [--data DIR] [--no-templates]\n", argv[0]);
      return 2;
    }
  }
  const double voxel = 32.65e-6;
  const Grid grid{size, size, size, voxel};
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(data)) {
    if (e.path().extension() == ".dat") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "no *.dat files in %s\n", data.c_str());
    return 2;
  }
  // Particles on a jittered K × K × (K−1) lattice; every second one in a row is pushed against
  // its neighbour so that about half the grains touch another.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> diameter_mm(1.0, 2.0), jitter(-0.15, 0.15);
  const double cell = static_cast<double>(size) * voxel / per_axis;
  const double cell_z = static_cast<double>(size) * voxel / (per_axis - 1);
  std::vector<PhantomParticle> particles;
  for (int k = 0; k < per_axis - 1; ++k) {
    for (int j = 0; j < per_axis; ++j) {
      for (int i = 0; i < per_axis; ++i) {
        const std::size_t f = particles.size() % files.size();
        auto s = ReadNistShFile(files[f].string());
        if (!s.ok()) {
          std::fprintf(stderr, "%s\n", s.status().message().c_str());
          return 1;
        }
        const double d_eq = std::cbrt(6.0 * ShMassProperties(s.value()).volume / std::numbers::pi);
        PhantomParticle p;
        p.surface = s->Scaled(diameter_mm(rng) * 1e-3 / d_eq);
        p.centre_m = Vec3((i + 0.5 + jitter(rng)) * cell, (j + 0.5 + jitter(rng)) * cell, (k + 0.5 + jitter(rng)) * cell_z);
        if (i % 2 == 1) {
          const PhantomParticle& left = particles.back();
          p.centre_m.y() = left.centre_m.y();
          p.centre_m.z() = left.centre_m.z();
          p.centre_m.x() = left.centre_m.x() + TouchingDistance(left.surface, p.surface, Vec3::UnitX()) - 0.5 * voxel;
        }
        particles.push_back(std::move(p));
      }
    }
  }
  std::fprintf(stderr, "imaging benchmark: %lld³ voxels of %.2f µm, %zu particles, %d threads\n",
               static_cast<long long>(size), voxel * 1e6, particles.size(), omp_get_max_threads());
  Stages stages;
  GreyVolume grey;
  stages.Run("render phantom (not pipeline)", [&] { grey = RenderPhantom(grid, particles); });
  const std::string tiff = (fs::temp_directory_path() / "graindem_imaging_bench.tif").string();
  if (Status s = WriteTiffVolume(tiff, grey, 16); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 1;
  }
  grey = GreyVolume();
  ResetPeakRss();
  const double baseline = PeakRssMiB();
  VolumeReadOptions read;
  read.voxel_size_m = voxel;
  stages.Run("read 16-bit TIFF", [&] {
    auto v = ReadVolume(tiff, read);
    if (v.ok()) grey = std::move(v->grey);
  });
  fs::remove(tiff);
  if (grey.data.empty()) return 1;
  GreyVolume median;
  stages.Run("median filter r = 1", [&] { median = MedianFilter(grey, 1); });
  grey = GreyVolume();
  std::uint16_t level = 0;
  MaskVolume mask;
  stages.Run("Otsu + threshold", [&] {
    level = OtsuLevel(median).value();
    mask = Threshold(median, level);
  });
  median = GreyVolume();
  std::int64_t filled = 0;
  stages.Run("fill cavities", [&] { filled = FillCavities(mask); });
  Volume<std::uint32_t> distance;
  stages.Run("distance transform", [&] { distance = SquaredDistanceTransform(mask); });
  LabelVolume labels;
  int found = 0;
  CtPipelineOptions options;
  stages.Run("watershed (h = 3 voxels)", [&] { found = Watershed(mask, distance, options.h_maxima_voxels, labels); });
  distance = Volume<std::uint32_t>();
  mask = MaskVolume();
  std::vector<LabelStatistics> stats;
  RemovalReport removal;
  stages.Run("statistics + border/size removal", [&] {
    stats = ComputeLabelStatistics(labels, found);
    removal = RemoveBorderAndSmall(labels, stats, options.min_particle_voxels);
  });
  std::vector<ShSurface> surfaces;
  int fit_failed = 0;
  stages.Run("surface points + SH fits (degree 15)", [&] {
    for (int l = 1; l <= removal.kept; ++l) {
      const LabelStatistics& st = stats[static_cast<std::size_t>(l)];
      std::vector<Vec3> points = ParticleSurfacePoints(labels, l, st.min, st.max);
      if (static_cast<int>(points.size()) > options.max_surface_points) {
        std::vector<Vec3> kept;
        const double step = static_cast<double>(points.size()) / options.max_surface_points;
        for (int k = 0; k < options.max_surface_points; ++k) kept.push_back(points[static_cast<std::size_t>(k * step)]);
        points = std::move(kept);
      }
      ShFitOptions fo;
      fo.center = st.centroid;
      auto fit = FitShSurface(points, fo);
      if (fit.ok()) {
        surfaces.push_back(fit->surface);
      } else {
        ++fit_failed;
      }
    }
  });
  if (templates) {
    stages.Run("templates (mesh, mass, OMCM)", [&] {
      for (std::size_t k = 0; k < surfaces.size(); ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "p%zu", k);
        (void)BuildShapeTemplate(surfaces[k], name, "bench", options.shape);
      }
    });
  }
  double total = 0.0;
  for (const Row& r : stages.rows()) total += r.seconds;
  total -= stages.rows().front().seconds;
  std::printf("\n| stage | time [s] | peak RSS [MiB] |\n|---|---|---|\n");
  for (const Row& r : stages.rows()) std::printf("| %s | %.2f | %.0f |\n", r.stage.c_str(), r.seconds, r.peak_mib);
  std::printf("| pipeline total (read → templates) | %.2f | |\n", total);
  std::printf("\n%lld³ voxels (%.0f MiB of 16-bit grey), %zu particles placed, Otsu level %u, %lld cavity voxels "
              "filled, %d found, %d at the border, %d below %lld voxels, %d kept, %d SH fits failed; RSS before "
              "reading %.0f MiB; %d threads\n",
              static_cast<long long>(size), static_cast<double>(grid.size()) * 2.0 / (1 << 20), particles.size(),
              static_cast<unsigned>(level), static_cast<long long>(filled), found, removal.border,
              removal.too_small, static_cast<long long>(options.min_particle_voxels), removal.kept, fit_failed,
              baseline, omp_get_max_threads());
  return 0;
}
