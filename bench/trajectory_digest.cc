// Bitwise fingerprints of short runs, to show that a change of the engine's structure or speed
// leaves the physics bit for bit as it was (docs/performance.md, "Checking that the physics is
// unchanged"): build this at two commits and compare the lines.
//
//   ./build/bench/bench_trajectory_digest            # ~20 s
//
// Each line: scene, steps, an FNV-1a digest of the bit patterns of every body's position,
// velocity, angular velocity and orientation, of the wall forces and of the contact forces, and
// the wall time per step. Scenes: a frictional sphere bed under gravity (walls, history), the
// same with rolling resistance, a bed of 3-sphere rigid clumps, and a small specimen consolidated
// and sheared (ChooseTimeStep, servo, shear box).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/fnv1a.h"
#include "engine/physics/contact_batch.h"
#include "engine/physics/world.h"
#include "engine/scenes/direct_shear.h"
#include "engine/scenes/specimen.h"
#include "engine/scenes/sphere_bed.h"

namespace {

using namespace graindem;

struct Digest {
  // The basis these digests have used since they were first recorded (one digit short of FNV's).
  Fnv1a fnv{1469598103934665603ull};
  void Add(double v) { fnv.Add(v); }
  void Add(const Vec3& v) {
    Add(v.x());
    Add(v.y());
    Add(v.z());
  }
};

std::uint64_t WorldDigest(const World& w) {
  Digest d;
  const Bodies& b = w.bodies();
  for (Index i = 0; i < b.size(); ++i) {
    d.Add(b.position[i]);
    d.Add(b.velocity[i]);
    d.Add(b.angular_velocity[i]);
    d.Add(b.orientation[i].coeffs().x());
    d.Add(b.orientation[i].coeffs().w());
  }
  for (const Vec3& f : w.wall_forces()) d.Add(f);
  for (const ContactRecord& c : w.Contacts()) {
    d.Add(c.normal_force);
    d.Add(c.tangential_force);
  }
  return d.fnv.value();
}

void Report(const char* name, World& world, int steps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) {
    if (Status st = world.Step(); !st.ok()) {
      std::printf("%-24s failed: %s\n", name, st.message().c_str());
      return;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-24s %6d steps  digest %016llx  %.3f ms/step\n", name, steps,
              static_cast<unsigned long long>(WorldDigest(world)), 1e3 * seconds / steps);
}

// The benchmark bed, each sphere with a reproducible velocity of up to 0.5 m/s per component so
// that most are in contact within the run (a lattice at rest would barely touch).
SceneDescription Bed(int count) {
  SphereBedOptions o;
  o.count = count;
  o.box_x = o.box_y = 10e-3;
  SceneDescription scene = MakeSphereBed(o);
  std::uint64_t state = 12345;
  auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
  };
  for (SphereSpec& s : scene.spheres) {
    s.velocity = Vec3(uniform(), uniform(), uniform());
    s.angular_velocity = 100.0 * Vec3(uniform(), uniform(), uniform());
  }
  return scene;
}

// The bed's spheres replaced by rods of three spheres (radius r/2, centres ±r/2 apart along a
// tilted axis), each with the mass and principal inertia of a solid capsule-like rod.
World ClumpBed(const SceneDescription& scene) {
  Bodies bodies;
  MemberSpheres members;
  for (size_t k = 0; k < scene.spheres.size(); ++k) {
    const SphereSpec& s = scene.spheres[k];
    const double r = 0.5 * s.radius;
    const std::vector<Vec3> offsets = {Vec3(-r, 0, 0), Vec3::Zero(), Vec3(r, 0, 0)};
    const std::vector<double> radii = {r, r, r};
    const double volume = 3.0 * 4.0 / 3.0 * 3.141592653589793 * r * r * r;
    const double mass = s.density * volume;
    const double ix = 0.4 * mass * r * r;
    const double iyz = ix + 2.0 / 3.0 * mass * r * r;
    const Quat q(
        Eigen::AngleAxisd(0.3 + 0.1 * static_cast<double>(k % 7), Vec3(0, 1, 1).normalized()));
    AddClumpBody(bodies, members, s.position, s.velocity, s.angular_velocity, q, mass, volume,
                 Vec3(ix, iyz, iyz), offsets, radii, s.material);
  }
  WorldSettings settings;
  settings.gravity = scene.gravity;
  settings.time_step = 2e-7;
  settings.max_speed = 50.0;
  return World(MaterialTable(scene.materials), std::move(bodies), std::move(members), scene.walls,
               settings);
}

}  // namespace

int main() {
  // The same digests on either contact-law path (GRAINDEM_CONTACT_ISA=scalar forces the scalar one).
  std::printf("contact law: %s\n", graindem::ContactInstructionSet());
  {
    auto world = BuildWorld(Bed(1500));
    Report("spheres+friction", *world, 4000);
  }
  {
    SceneDescription scene = Bed(800);
    scene.rolling_resistance = true;
    scene.materials[0].rolling_friction = 0.1;
    auto world = BuildWorld(scene);
    Report("spheres+rolling", *world, 3000);
  }
  {
    World world = ClumpBed(Bed(400));
    Report("clumps", world, 3000);
  }
  // The specimen numbered as inserted (the scene as since 566f723) and along the curve (the
  // default since 2026-12-17).
  const std::pair<BodyOrder, const char*> orders[] = {
      {BodyOrder::kInsertion, "specimen+shear"}, {BodyOrder::kSpaceFillingCurve, "specimen+shear, curve"}};
  for (const auto& [order, name] : orders) {
    SpecimenOptions o;
    o.count = 150;
    o.body_order = order;
    o.sizes.basis = SizeBasis::kByNumber;  // the scene as since 566f723 (the default is by mass now)
    o.box_x_m = o.box_y_m = 8e-3;
    o.height_m = 16e-3;
    o.rayleigh_fraction = 0.2;
    o.consolidation.wall_speed_m_s = 0.2;
    o.consolidation.target_stress_pa = 50e3;
    o.consolidation.max_time_s = 0.5;
    const auto t0 = std::chrono::steady_clock::now();
    auto sp = MakeSpecimen(o);
    if (!sp.ok()) {
      std::printf("specimen failed: %s\n", sp.status().message().c_str());
      return 1;
    }
    DirectShearOptions s;
    s.shear_velocity_m_s = 0.05;
    s.max_shear_ratio = 0.03;
    s.rayleigh_fraction = 0.2;
    s.snapshot_ratios.clear();
    s.residual_from_ratio = 0.02;
    auto r = RunDirectShear(*sp, s);
    if (!r.ok()) {
      std::printf("shear failed: %s\n", r.status().message().c_str());
      return 1;
    }
    Digest d;
    for (Index i = 0; i < sp->bodies.size(); ++i) d.Add(sp->bodies.position[i]);
    for (const ShearSample& x : r->series) {
      d.Add(x.shear_stress_pa);
      d.Add(x.normal_stress_pa);
      d.Add(x.top_wall_z_m);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-24s %6lld steps  digest %016llx  %.1f s in all\n", name,
                static_cast<long long>(sp->run.steps + r->steps),
                static_cast<unsigned long long>(d.fnv.value()), seconds);
  }
  return 0;
}
