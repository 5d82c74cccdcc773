// What the numbering of a specimen's bodies costs: the same inserted sample (the paper's 18.29 g
// in the 25 × 25 mm box, spheres or clumps from a template library) numbered as inserted (largest
// first, at random places) and along a space-filling curve (SpecimenOptions::body_order), each
// stepped as the consolidation's approach steps it (both walls closing at 0.1 m/s, gravity,
// frictionless, the contact-rule time step for clumps and 0.1 t_R for spheres), timed side by
// side: the two orders alternate within every repeat.
//
//   bench_body_order [--templates LIB.h5] [--prep-steps 2000] [--steps 2000] [--repeats 3]
//                    [--threads N] [--mass_g 18.29] [--prep_speed 1] [--prep_height 1.3]
//
// To reach a packed state at little cost the walls first close at --prep_speed [m/s] until the
// gap is --prep_height × the height the solid would fill at e = 0.6, then at the approach's
// 0.1 m/s for --prep-steps before the timed steps.
//
// Prints, per order, the median ns per member-step and the work the force pass walks (listed
// pairs and contacts per member), which must agree between the orders: the particles are the
// same, only their numbers differ.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_templates.h"
#include "engine/physics/time_step.h"
#include "engine/physics/world.h"
#include "engine/scenes/specimen.h"

namespace {

using namespace graindem;

std::unique_ptr<World> ApproachWorld(const LooseSample& sample, const SpecimenOptions& o) {
  const double h = o.height_m;
  std::vector<Wall> walls = SpecimenBoxWalls(o.box_x_m, o.box_y_m, h);
  const double speed = o.consolidation.wall_speed_m_s;
  walls[0].velocity = speed * walls[0].normal;
  walls[1].velocity = speed * walls[1].normal;
  Material frictionless = o.material;
  frictionless.friction = 0.0;
  MaterialTable materials({frictionless});
  TimeStepRequest request;
  request.rule = o.time_step_rule;  // auto: Rayleigh for plain spheres, contact for clumps
  request.rayleigh_fraction = o.rayleigh_fraction;
  request.load.impact_speed = 2.0 * (speed + std::sqrt(2.0 * o.gravity.norm() * h));
  request.load.stress = o.consolidation.target_stress_pa;
  request.load.wall_materials = {0};
  const TimeStepChoice step = ChooseTimeStep(
      RayleighSpheresOf(sample.bodies, sample.members, materials, o.density_kg_m3),
      ContactStepBodiesOf(sample.bodies, sample.members), materials, request);
  WorldSettings settings;
  settings.gravity = o.gravity;
  settings.time_step = step.time_step;
  settings.max_speed = 10.0;
  return std::make_unique<World>(std::move(materials), sample.bodies, sample.members, walls,
                                 settings);
}

struct Run {
  std::vector<double> ns_per_member_step;
  double listed_per_member = 0.0, contacts_per_member = 0.0, kinetic_j = 0.0;
  Index members = 0, bodies = 0;
  double time_step = 0.0, gap_m = 0.0;
  long long fast_steps = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string templates;
  long long prep_steps = 2000, steps = 2000;
  int repeats = 3, threads = 0;
  double mass_g = 18.29, prep_speed = 1.0, prep_height = 1.3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const char* f = argv[i];
    const char* v = argv[i + 1];
    if (!std::strcmp(f, "--templates")) templates = v;
    else if (!std::strcmp(f, "--prep-steps")) prep_steps = std::atoll(v);
    else if (!std::strcmp(f, "--steps")) steps = std::atoll(v);
    else if (!std::strcmp(f, "--repeats")) repeats = std::atoi(v);
    else if (!std::strcmp(f, "--threads")) threads = std::atoi(v);
    else if (!std::strcmp(f, "--mass_g")) mass_g = std::atof(v);
    else if (!std::strcmp(f, "--prep_speed")) prep_speed = std::atof(v);
    else if (!std::strcmp(f, "--prep_height")) prep_height = std::atof(v);
    else {
      std::fprintf(stderr, "unknown flag %s\n", f);
      return 2;
    }
  }
  if (threads > 0) omp_set_num_threads(threads);
  SpecimenOptions o;
  o.total_mass_kg = mass_g * 1e-3;
  if (!templates.empty()) o.shape_source = bench::LoadTemplatesOrExit(templates).source;
  const BodyOrder orders[2] = {BodyOrder::kInsertion, BodyOrder::kSpaceFillingCurve};
  const char* names[2] = {"as inserted", "space-filling curve"};
  std::unique_ptr<World> worlds[2];
  Run runs[2];
  for (int k = 0; k < 2; ++k) {
    o.body_order = orders[k];
    auto sample = InsertLooseSample(o);
    if (!sample.ok()) {
      std::fprintf(stderr, "error: %s\n", sample.status().message().c_str());
      return 1;
    }
    worlds[k] = ApproachWorld(sample.value(), o);
    runs[k].members = worlds[k]->members().size();
    runs[k].bodies = worlds[k]->bodies().size();
    runs[k].time_step = worlds[k]->settings().time_step;
    // The walls close at prep_speed until the gap is prep_height × the height of the solid at
    // the paper's densest packing (e ≈ 0.6), then at the approach's speed for prep_steps.
    double solid = 0.0;
    for (double v : sample->body_volume_m3) solid += v;
    const double target_gap =
        prep_height * ExpectedConsolidatedHeight(solid, o.box_x_m * o.box_y_m) * 1.6;
    std::vector<Wall>& walls = worlds[k]->walls();
    walls[0].velocity = prep_speed * walls[0].normal;
    walls[1].velocity = prep_speed * walls[1].normal;
    long long fast = 0;
    while (walls[1].point.z() - walls[0].point.z() > target_gap) {
      if (Status st = worlds[k]->Step(); !st.ok()) {
        std::fprintf(stderr, "error: %s\n", st.message().c_str());
        return 1;
      }
      ++fast;
    }
    walls[0].velocity = o.consolidation.wall_speed_m_s * walls[0].normal;
    walls[1].velocity = o.consolidation.wall_speed_m_s * walls[1].normal;
    for (long long s = 0; s < prep_steps; ++s) {
      if (Status st = worlds[k]->Step(); !st.ok()) {
        std::fprintf(stderr, "error: %s\n", st.message().c_str());
        return 1;
      }
    }
    runs[k].fast_steps = fast;
    runs[k].gap_m = walls[1].point.z() - walls[0].point.z();
  }
  std::printf("%s: %d bodies, %d member spheres, time step %.3g s; walls closed at %.2g m/s for "
              "%lld steps, then at %.2g m/s for %lld (gap %.2f mm), then %d repeats of %lld "
              "steps per order, %d threads\n",
              templates.empty() ? "spheres" : templates.c_str(), runs[0].bodies, runs[0].members,
              runs[0].time_step, prep_speed, runs[0].fast_steps, o.consolidation.wall_speed_m_s,
              prep_steps, 1e3 * runs[0].gap_m, repeats, steps, omp_get_max_threads());
  for (int r = 0; r < repeats; ++r) {
    for (int k = 0; k < 2; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      for (long long s = 0; s < steps; ++s) {
        if (Status st = worlds[k]->Step(); !st.ok()) {
          std::fprintf(stderr, "error: %s\n", st.message().c_str());
          return 1;
        }
      }
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      runs[k].ns_per_member_step.push_back(1e9 * sec / static_cast<double>(steps) /
                                           static_cast<double>(runs[k].members));
    }
  }
  for (int k = 0; k < 2; ++k) {
    const World& w = *worlds[k];
    runs[k].listed_per_member =
        static_cast<double>(w.neighbors().pair_count()) / static_cast<double>(runs[k].members);
    runs[k].contacts_per_member =
        static_cast<double>(w.Contacts().size()) / static_cast<double>(runs[k].members);
    runs[k].kinetic_j = w.TranslationalKineticEnergy() + w.RotationalKineticEnergy();
    std::vector<double> t = runs[k].ns_per_member_step;
    std::sort(t.begin(), t.end());
    std::printf("%-20s  %7.1f ns per member-step (median; %.1f–%.1f)  listed pairs %.3f and "
                "contacts %.3f per member  kinetic energy %.6g J\n",
                names[k], t[t.size() / 2], t.front(), t.back(), runs[k].listed_per_member,
                runs[k].contacts_per_member, runs[k].kinetic_j);
  }
  std::vector<double> a = runs[0].ns_per_member_step, b = runs[1].ns_per_member_step;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::printf("as inserted / along the curve: %.2f\n", a[a.size() / 2] / b[b.size() / 2]);
  return 0;
}
