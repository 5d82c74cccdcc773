// Run time against error for the clump mass properties: the paper's Monte Carlo (eqs. 4–7)
// against randomised quasi-Monte Carlo (Sobol + random shift), on a ~30-sphere clump of a real
// particle. Reports, for each method, the points and the time needed for a 1% and a 0.1%
// RMS volume error, and their ratio (Monte Carlo / quasi-Monte Carlo) measured in this run.
//   bench_shape_sampling [COEFFICIENT_FILE]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/shape/nist_sh_file.h"
#include "engine/shape/shape_template.h"

namespace {

using graindem::SamplingMethod;

struct Point {
  std::int64_t n;
  double rms, seconds;
};

Point Measure(const std::vector<graindem::Sphere>& spheres, SamplingMethod method, std::int64_t n,
              double reference) {
  const int seeds = 8;
  double sq = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < seeds; ++s) {
    // 16 replicas for quasi-Monte Carlo (its error estimate needs them); Monte Carlo's error
    // does not depend on how the points are split.
    const graindem::SamplingOptions o{method, n / 16, 16, static_cast<std::uint64_t>(1000 + s)};
    const double v = graindem::ClumpMassProperties(spheres, o).estimate.volume;
    sq += (v / reference - 1) * (v / reference - 1);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / seeds;
  return {n, std::sqrt(sq / seeds), seconds};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1]
                                    : std::string(GRAINDEM_SOURCE_DIR) +
                                          "/data/nist-sand-sh/MA106A-1-fine/MA106A-1-fine-anm-00003.dat";
  auto surface = graindem::ReadNistShFile(file);
  if (!surface.ok()) {
    std::fprintf(stderr, "%s\n", surface.status().message().c_str());
    return 1;
  }
  graindem::ShapeTemplateOptions o;
  o.method = graindem::FillingMethod::kPaper;
  o.filling = {0.02, 0.10, 1.0, 1, graindem::FillingOrder::kLargestFirst, 30};
  auto t = graindem::BuildShapeTemplate(surface.value(), "clump", file, o);
  if (!t.ok()) {
    std::fprintf(stderr, "%s\n", t.status().message().c_str());
    return 1;
  }
  // Reference: quasi-Monte Carlo with 2^26 points (its own standard error is reported).
  const graindem::SampledMassProperties ref = graindem::ClumpMassProperties(
      t->spheres, {SamplingMethod::kQuasiMonteCarlo, 1 << 22, 16, 7});
  std::printf("clump of %zu spheres; reference volume %.6e m^3 (+- %.1e relative)\n",
              t->spheres.size(), ref.estimate.volume, ref.volume_error / ref.estimate.volume);
  std::printf("%-18s %10s %12s %12s\n", "method", "points", "rms error", "time [s]");
  double time_to[2][2] = {{NAN, NAN}, {NAN, NAN}};
  std::int64_t points_to[2][2] = {{0, 0}, {0, 0}};
  const SamplingMethod methods[2] = {SamplingMethod::kMonteCarlo, SamplingMethod::kQuasiMonteCarlo};
  const double targets[2] = {1e-2, 1e-3};
  for (int m = 0; m < 2; ++m) {
    for (std::int64_t n = 1 << 10; n <= (std::int64_t{1} << 24); n *= 2) {
      const Point p = Measure(t->spheres, methods[m], n, ref.estimate.volume);
      std::printf("%-18s %10lld %12.3e %12.4f\n", graindem::SamplingMethodName(methods[m]),
                  static_cast<long long>(p.n), p.rms, p.seconds);
      for (int k = 0; k < 2; ++k) {
        if (std::isnan(time_to[m][k]) && p.rms <= targets[k]) {
          time_to[m][k] = p.seconds;
          points_to[m][k] = p.n;
        }
      }
      if (!std::isnan(time_to[m][1])) break;
    }
  }
  for (int k = 0; k < 2; ++k) {
    std::printf("to %.1f%% volume error: Monte Carlo %lld points %.4f s, quasi-Monte Carlo %lld points "
                "%.4f s, ratio %.1fx\n",
                100 * targets[k], static_cast<long long>(points_to[0][k]), time_to[0][k],
                static_cast<long long>(points_to[1][k]), time_to[1][k], time_to[0][k] / time_to[1][k]);
  }
  return 0;
}
