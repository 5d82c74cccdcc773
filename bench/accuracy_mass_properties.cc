// Run time against error for mass properties by sampling (docs/performance.md, "Run time
// against error"): Monte Carlo (the paper's eqs. 4–7), randomised quasi-Monte Carlo (Sobol +
// random shift, engine/shape/sampled_mass_properties.h) and a regular grid (cell midpoints),
// against the exact volume and principal moments of a triaxial ellipsoid (semi-axes 1, 0.7,
// 0.5 mm, tilted so that it is not aligned with the sampling box):
//   V = 4/3 π abc, I_a = V (b² + c²) / 5 per unit density (and cyclic).
// Error: RMS over 8 seeds (the grid: over 8 random offsets of the grid) of the relative volume
// error and of the largest relative principal-moment error, with the CPU time per estimate.
// Writes docs/figures/accuracy_mass_properties.{dat,gp,svg} and a Pareto table.
//   bench_accuracy_mass_properties [--figures DIR]
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "engine/shape/sampled_mass_properties.h"

namespace {

using namespace graindem;  // NOLINT

struct Ellipsoid {
  Vec3 semi{1e-3, 0.7e-3, 0.5e-3};
  Mat3 rot = Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  bool Inside(const Vec3& p) const {
    const Vec3 q = rot.transpose() * p;
    return (q.cwiseQuotient(semi)).squaredNorm() <= 1.0;
  }
  Aabb Box() const {
    Aabb box;
    for (int a = 0; a < 3; ++a) {
      // Half extent along world axis a: sqrt(Σ_k (R_ak s_k)²).
      const double h = std::sqrt((rot.row(a).transpose().cwiseProduct(semi)).squaredNorm());
      box.lower[a] = -h;
      box.upper[a] = h;
    }
    return box;
  }
  double Volume() const { return 4.0 / 3.0 * std::numbers::pi * semi.prod(); }
  Vec3 Moments() const {  // ascending
    const double v = Volume();
    const double a = semi.x(), b = semi.y(), c = semi.z();
    Vec3 m(v * (b * b + c * c) / 5.0, v * (a * a + c * c) / 5.0, v * (a * a + b * b) / 5.0);
    std::sort(m.data(), m.data() + 3);
    return m;
  }
};

// Midpoint rule on an n × n × n grid over the box, shifted by `offset` (fractions of a cell).
MassProperties Grid(const Ellipsoid& e, int n, const Vec3& offset) {
  const Aabb box = e.Box();
  const Vec3 cell = box.size() / n;
  const double dv = cell.prod();
  VolumeMoments m;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const Vec3 p = box.lower + (Vec3(i, j, k) + offset).cwiseProduct(cell);
        if (!e.Inside(p)) continue;
        m.volume += dv;
        m.first += dv * p;
        m.second += dv * p * p.transpose();
      }
    }
  }
  return MassPropertiesFromMoments(m);
}

// CPU time of this thread [s] (steadier than wall time on a shared machine).
double CpuNow() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Point {
  std::string method;
  std::int64_t points = 0;
  double volume_rms = 0.0, moment_rms = 0.0, seconds = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string figures = std::string(GRAINDEM_SOURCE_DIR) + "/docs/figures";
  for (int a = 1; a + 1 < argc; ++a) {
    if (std::string(argv[a]) == "--figures") figures = argv[++a];
  }
  const Ellipsoid e;
  const double v_exact = e.Volume();
  const Vec3 i_exact = e.Moments();
  const int seeds = 8;
  std::vector<Point> points;
  auto errors = [&](const MassProperties& mp, double& sv, double& si) {
    const PrincipalFrame pf = ComputePrincipalFrame(mp.inertia);
    const double ev = mp.volume / v_exact - 1.0;
    double ei = 0.0;
    for (int k = 0; k < 3; ++k) ei = std::max(ei, std::abs(pf.moments[k] / i_exact[k] - 1.0));
    sv += ev * ev;
    si += ei * ei;
  };
  for (SamplingMethod method : {SamplingMethod::kMonteCarlo, SamplingMethod::kQuasiMonteCarlo}) {
    for (std::int64_t n = std::int64_t{1} << 12; n <= (std::int64_t{1} << 22); n *= 2) {
      Point p{SamplingMethodName(method), n};
      double sv = 0.0, si = 0.0;
      const double start = CpuNow();
      for (int s = 0; s < seeds; ++s) {
        const SamplingOptions o{method, n / 16, 16, static_cast<std::uint64_t>(100 + s)};
        const SampledMassProperties r =
            SampleMassProperties(e.Box(), [&](const Vec3& x) { return e.Inside(x); }, o);
        errors(r.estimate, sv, si);
      }
      p.seconds = (CpuNow() - start) / seeds;
      p.volume_rms = std::sqrt(sv / seeds);
      p.moment_rms = std::sqrt(si / seeds);
      points.push_back(p);
    }
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int n = 16; n <= 160; n = static_cast<int>(n * 1.6)) {
    Point p{"grid", static_cast<std::int64_t>(n) * n * n};
    double sv = 0.0, si = 0.0;
    const double start = CpuNow();
    for (int s = 0; s < seeds; ++s) errors(Grid(e, n, Vec3(u01(rng), u01(rng), u01(rng))), sv, si);
    p.seconds = (CpuNow() - start) / seeds;
    p.volume_rms = std::sqrt(sv / seeds);
    p.moment_rms = std::sqrt(si / seeds);
    points.push_back(p);
  }

  std::printf("## Mass properties of a tilted triaxial ellipsoid (1 × 0.7 × 0.5 mm): error "
              "against exact\n\n| method | points | CPU time [ms] | volume error RMS | principal "
              "moment error RMS (largest of 3) | Pareto |\n|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < points.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < points.size(); ++j) {
      if (j != i && points[j].seconds <= points[i].seconds &&
          points[j].volume_rms <= points[i].volume_rms &&
          points[j].moment_rms <= points[i].moment_rms) {
        dominated = true;
      }
    }
    std::printf("| %s | %lld | %.3f | %.2e | %.2e | %s |\n", points[i].method.c_str(),
                static_cast<long long>(points[i].points), 1e3 * points[i].seconds,
                points[i].volume_rms, points[i].moment_rms, dominated ? "" : "yes");
  }

  const std::string dat = figures + "/accuracy_mass_properties.dat";
  FILE* f = std::fopen((dat + ".tmp").c_str(), "w");
  if (f == nullptr) {
    std::printf("cannot write %s\n", dat.c_str());
    return 1;
  }
  // One gnuplot data block per method (separated by two blank lines).
  std::string last;
  for (const Point& p : points) {
    if (!last.empty() && p.method != last) std::fprintf(f, "\n\n");
    if (p.method != last) std::fprintf(f, "# %s: points seconds volume_rms moment_rms\n", p.method.c_str());
    std::fprintf(f, "%lld %.6e %.6e %.6e\n", static_cast<long long>(p.points), p.seconds,
                 p.volume_rms, p.moment_rms);
    last = p.method;
  }
  std::fclose(f);
  std::rename((dat + ".tmp").c_str(), dat.c_str());
  const std::string gp = figures + "/accuracy_mass_properties.gp";
  if (FILE* g = std::fopen((gp + ".tmp").c_str(), "w")) {
    std::fprintf(g,
                 "set terminal svg size 900,380 dynamic font 'sans,11'\n"
                 "set output 'accuracy_mass_properties.svg'\n"
                 "set multiplot layout 1,2\nset logscale xy\nset grid\nset key bottom left\nset format y '%%.0e'\n"
                 "set xlabel 'sample points'\nset ylabel 'relative error (RMS over 8 seeds)'\n"
                 "set title 'Volume error'\n"
                 "plot 'accuracy_mass_properties.dat' i 0 u 1:3 w lp pt 7 t 'Monte Carlo', \\\n"
                 "     '' i 1 u 1:3 w lp pt 5 t 'quasi-Monte Carlo', '' i 2 u 1:3 w lp pt 9 t 'grid'\n"
                 "set xlabel 'CPU time per estimate [s]'\nset title 'Principal moment error against run time'\n"
                 "plot 'accuracy_mass_properties.dat' i 0 u 2:4 w lp pt 7 t 'Monte Carlo', \\\n"
                 "     '' i 1 u 2:4 w lp pt 5 t 'quasi-Monte Carlo', '' i 2 u 2:4 w lp pt 9 t 'grid'\n"
                 "unset multiplot\n");
    std::fclose(g);
    std::rename((gp + ".tmp").c_str(), gp.c_str());
    const std::string cmd = "cd '" + figures + "' && gnuplot accuracy_mass_properties.gp";
    if (std::system(cmd.c_str()) != 0) std::printf("gnuplot failed (figure not rendered)\n");
  }
  return 0;
}
