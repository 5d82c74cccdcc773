// graindem against LIGGGHTS 3.8 `fix multisphere` on the identical settled bed of rigid clumps
// of one template (default 500 clumps of the first NIST template filled with the paper's method
// capped at 30 members, r_eq = 0.5 mm, paper material).
//
//   bench_multisphere [--library DIR|FILE.h5] [--method paper|optimized] [--max-spheres 30]
//                     [--clumps 500] [--steps 2000] [--fall-steps N] [--settle-steps N]
//                     [--work DIR] [--ranks 1] [--rule auto|rayleigh|contact]
//
// LIGGGHTS inserts the clumps at random into the box, rains them under 10 g and settles them
// under 1 g (tests/support/liggghts_driver.h, RunMultisphereBed), writes the member positions of
// the settled bed and runs `--steps` more steps, timed by its own "Loop time". graindem then
// fits each clump's pose to those member positions (Kabsch: position and orientation of the
// template frame) and runs the same `--steps` from that bed at the same step and skin, one
// thread, timed by the stepping loop's wall clock (as LIGGGHTS' Loop time). Both take the step
// graindem chooses for this template (`--rule auto`, the default: 0.1 t_crit of the contact
// rule; `rayleigh`: 0.1 t_R of the smallest member). Printed: member-sphere steps per second
// of each and the ratio.
#include <omp.h>

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "bench/bench_templates.h"
#include "engine/io/template_library.h"
#include "engine/scenes/scene.h"
#include "engine/scenes/template_shape_source.h"
#include "engine/shape/nist_sh_file.h"
#include "engine/shape/shape_template.h"
#include "tests/support/liggghts_driver.h"

namespace {

using namespace graindem;

// Rotation R and translation t with x ≈ R o + t in the least-squares sense (Kabsch).
void FitPose(const std::vector<Vec3>& o, const Vec3* x, Vec3& t, Quat& q, double& residual) {
  const size_t n = o.size();
  Vec3 co = Vec3::Zero(), cx = Vec3::Zero();
  for (size_t m = 0; m < n; ++m) {
    co += o[m];
    cx += x[m];
  }
  co /= static_cast<double>(n);
  cx /= static_cast<double>(n);
  Mat3 h = Mat3::Zero();
  for (size_t m = 0; m < n; ++m) h += (o[m] - co) * (x[m] - cx).transpose();
  Eigen::JacobiSVD<Mat3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Mat3 r = svd.matrixV() * d * svd.matrixU().transpose();
  t = cx - r * co;
  q = Quat(r).normalized();
  residual = 0.0;
  for (size_t m = 0; m < n; ++m) residual = std::max(residual, (r * o[m] + t - x[m]).norm());
}

}  // namespace

int main(int argc, char** argv) {
  std::string library = "data/nist-sand-sh/MA106A-1-fine", method = "paper",
              work = "bench_multisphere_work";
  int max_spheres = 30, clumps = 500, ranks = 1;
  std::string rule_name = "auto";
  long long steps = 2000, fall_steps = -1, settle_steps = -1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--library") library = argv[i + 1];
    else if (a == "--method") method = argv[i + 1];
    else if (a == "--max-spheres") max_spheres = std::atoi(argv[i + 1]);
    else if (a == "--clumps") clumps = std::atoi(argv[i + 1]);
    else if (a == "--steps") steps = std::atoll(argv[i + 1]);
    else if (a == "--fall-steps") fall_steps = std::atoll(argv[i + 1]);
    else if (a == "--settle-steps") settle_steps = std::atoll(argv[i + 1]);
    else if (a == "--work") work = argv[i + 1];
    else if (a == "--ranks") ranks = std::atoi(argv[i + 1]);
    else if (a == "--rule") rule_name = argv[i + 1];
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (!liggghts::Available()) {
    std::fprintf(stderr, "liggghts is not on PATH (apt-get install liggghts)\n");
    return 1;
  }
  omp_set_num_threads(1);
  auto lib = bench::LoadBenchTemplates(library, method == "paper", max_spheres, 1);
  if (!lib.ok() || lib->empty()) {
    std::fprintf(stderr, "%s: %s\n", library.c_str(),
                 lib.ok() ? "no templates" : lib.status().message().c_str());
    return 1;
  }
  const TemplateShape shape = ToTemplateShape(lib->front());
  const double r_eq = 0.5e-3, density = 2600.0;
  const double scale = r_eq / std::cbrt(3.0 * shape.volume_m3 / (4.0 * std::numbers::pi));
  ClumpType type;
  type.name = shape.name;
  double reach = 0.0;
  for (const Sphere& m : shape.members) {
    type.member_offsets.push_back(scale * m.center);
    type.member_radii.push_back(scale * m.radius);
    reach = std::max(reach, scale * (m.center.norm() + m.radius));
  }
  type.volume = shape.volume_m3 * std::pow(scale, 3);
  type.mass = density * type.volume;
  type.principal_inertia = density * shape.principal_moments_m5 * std::pow(scale, 5);
  const Index members = static_cast<Index>(type.member_radii.size());
  const Material material{"paper_sand", 5e7, 0.15, 0.3, 0.4, 0.0};

  // Box: about 12 r_eq wide; the insertion block holds the clumps at ~12 % solid fraction
  // (insert/pack places fewer than asked at 20 %: 467 of 500).
  const double box = 12.0 * 2.0 * r_eq;
  const double insert_height = std::max(clumps * type.volume / (0.12 * box * box), 6.0 * reach);
  auto plane = [](Vec3 p, Vec3 n) {
    Wall w;
    w.point = p;
    w.normal = n;
    return w;
  };
  SceneDescription scene;
  scene.materials = {material};
  scene.gravity = Vec3(0, 0, -9.81);
  scene.duration = 1.0;
  scene.clump_types = {type};
  scene.walls = {plane(Vec3::Zero(), Vec3::UnitZ()), plane(Vec3::Zero(), Vec3::UnitX()),
                 plane(Vec3(box, 0, 0), -Vec3::UnitX()), plane(Vec3::Zero(), Vec3::UnitY()),
                 plane(Vec3(0, box, 0), -Vec3::UnitY())};
  // The step: graindem's default for this template, from one clump at rest.
  ClumpSpec probe;
  probe.position = Vec3(0.5 * box, 0.5 * box, reach);
  scene.clumps = {probe};
  StatusOr<TimeStepRule> rule = ParseTimeStepRule(rule_name, "--rule");
  if (!rule.ok()) {
    std::fprintf(stderr, "%s\n", rule.status().message().c_str());
    return 2;
  }
  scene.time_step_rule = *rule;
  StatusOr<TimeStepChoice> dt = ChooseTimeStep(scene);
  if (!dt.ok()) return 1;
  double r_min = 1e9;
  for (double r : type.member_radii) r_min = std::min(r_min, r);
  const double skin = 0.5 * r_min;  // graindem's default
  // Settling at 2.5× the step (0.25 t_R): 0.02 s of fall under 10 g, 0.015 s under 1 g.
  const double settle_dt = 2.5 * dt->time_step;
  if (fall_steps < 0) fall_steps = static_cast<long long>(0.02 / settle_dt);
  if (settle_steps < 0) settle_steps = static_cast<long long>(0.015 / settle_dt);

  liggghts::MultisphereBedOptions lo;
  lo.work_dir = work;
  lo.member_offsets = type.member_offsets;
  lo.member_radii = type.member_radii;
  lo.density = density;
  lo.material = material;
  lo.clumps = clumps;
  lo.box = Vec3(box, box, 1.5 * insert_height + 4.0 * reach);
  lo.insert_lo = Vec3(reach, reach, reach);
  lo.insert_hi = Vec3(box - reach, box - reach, insert_height + reach);
  lo.settle_time_step = settle_dt;
  lo.fall_steps = fall_steps;
  lo.settle_steps = settle_steps;
  lo.time_step = dt->time_step;
  lo.neighbor_skin = skin;
  lo.timed_steps = steps;
  lo.mpi_ranks = ranks;
  std::printf("# %d clumps of %s (%d members, r_eq = %.3g m, smallest member %.3g m), box %.3g m "
              "wide; step %.4g s (%s), skin %.3g m; LIGGGHTS settles in %lld + %lld steps of "
              "%.3g s, then both run %lld steps\n",
              clumps, type.name.c_str(), static_cast<int>(members), r_eq, r_min, box,
              dt->time_step, TimeStepRuleName(dt->rule), skin, fall_steps, settle_steps,
              settle_dt, steps);
  const auto t_lig = std::chrono::steady_clock::now();
  StatusOr<liggghts::MultisphereBedResult> bed = liggghts::RunMultisphereBed(lo);
  if (!bed.ok()) {
    std::fprintf(stderr, "%s\n", bed.status().message().c_str());
    return 1;
  }
  if (bed->clumps_inserted < clumps) {
    std::printf("WARNING: LIGGGHTS inserted only %d of %d clumps\n", bed->clumps_inserted,
                clumps);
  }
  std::printf("LIGGGHTS: %d clumps inserted; whole run %.0f s of wall time\n",
              bed->clumps_inserted,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_lig).count());

  // graindem: the same bed, each clump's pose fitted to LIGGGHTS' member positions.
  scene.clumps.clear();
  double worst_fit = 0.0;
  for (int k = 0; k < bed->clumps_inserted; ++k) {
    ClumpSpec c;
    double residual = 0.0;
    FitPose(type.member_offsets, &bed->member_position[static_cast<size_t>(k) * members],
            c.position, c.orientation, residual);
    worst_fit = std::max(worst_fit, residual);
    scene.clumps.push_back(c);
  }
  scene.time_step = dt->time_step;
  scene.neighbor_skin = skin;
  StatusOr<World> world = BuildWorld(scene);
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", world.status().message().c_str());
    return 1;
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < steps; ++i) {
    if (Status s = world->Step(); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double member_steps =
      static_cast<double>(steps) * static_cast<double>(bed->clumps_inserted) * members;
  const double g_rate = member_steps / sec, l_rate = member_steps / bed->loop_seconds;
  std::printf("pose fit: largest member residual %.3g m; %.2f contacts per member at the end\n",
              worst_fit, static_cast<double>(world->Contacts().size()) /
                             static_cast<double>(world->members().size()));
  std::printf("LIGGGHTS %d rank(s): %.3e member-sphere-steps/s (loop time %.3f s)\n", ranks,
              l_rate, bed->loop_seconds);
  std::printf("graindem 1 thread : %.3e member-sphere-steps/s (%.3f s)\n", g_rate, sec);
  std::printf("graindem / LIGGGHTS = %.2f\n", g_rate / l_rate);
  return 0;
}
