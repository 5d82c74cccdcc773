// World-level properties: thread-count independence, settling, kernel specialisations, wall
// forces, neighbour list, time-step limits and the blow-up guard.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <random>

#include "engine/physics/contact_batch.h"
#include "engine/physics/time_step.h"
#include "engine/scenes/scene.h"
#include "engine/scenes/sphere_bed.h"
#include "tests/engine/test_util.h"

namespace graindem {
namespace {

using testing::FloorPlane;
using testing::MakeWorld;
using testing::PaperMaterial;

SceneDescription SmallBed(int count, double box) {
  SphereBedOptions o;
  o.count = count;
  o.box_x = box;
  o.box_y = box;
  return MakeSphereBed(o);
}

std::vector<Vec3> RunSteps(const SceneDescription& scene, int steps, int threads) {
  omp_set_num_threads(threads);
  auto world = BuildWorld(scene);
  EXPECT_TRUE(world.ok()) << world.status().message();
  for (int i = 0; i < steps; ++i) EXPECT_TRUE(world->Step().ok());
  EXPECT_GT(world->Contacts().size(), 50u);  // the comparison covers real contact forces
  std::vector<Vec3> state = world->bodies().position;
  state.insert(state.end(), world->bodies().velocity.begin(), world->bodies().velocity.end());
  state.insert(state.end(), world->bodies().angular_velocity.begin(),
               world->bodies().angular_velocity.end());
  for (const Vec3& f : world->wall_forces()) state.push_back(f);
  return state;
}

TEST(Determinism, OneAndTwoThreadsGiveBitwiseIdenticalResults) {
  // Above the parallel threshold, so the two-thread run really splits the loops.
  SceneDescription scene = SmallBed(1200, 12e-3);
  // Start the spheres moving so that contacts form within the test's steps.
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 0.3);
  // Lattice squeezed by 8%: the largest spheres start slightly overlapping, contacts at once.
  for (SphereSpec& s : scene.spheres) {
    s.position *= 0.92;
    s.velocity = Vec3(n01(rng), n01(rng), n01(rng) - 0.5);
  }
  const auto one = RunSteps(scene, 1500, 1);
  const auto two = RunSteps(scene, 1500, 2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(Vec3)), 0);
}

TEST(Settling, BedUnderGravityComesToRest) {
  // Without rolling resistance the Hertz–Mindlin law (as LIGGGHTS) lets a lone sphere roll on
  // the floor for ever at constant speed (seen: 1.4 mm/s after 1 s), so "at rest" needs the
  // CDT rolling resistance of real sand contacts (μr = 0.05).
  SceneDescription scene = SmallBed(48, 6.5e-3);
  scene.rolling_resistance = true;
  scene.materials[0].rolling_friction = 0.05;
  auto world = BuildWorld(scene);
  ASSERT_TRUE(world.ok());
  double peak = 0.0, last = 0.0;
  const auto steps = static_cast<int>(0.3 / world->time_step());
  for (int i = 0; i < steps; ++i) {
    ASSERT_TRUE(world->Step().ok());
    if (i % 100 == 0) {
      // Translational energy: neither Hertz–Mindlin nor CDT resists twisting, so a sphere
      // spinning about its contact normal keeps a tiny rotational energy for ever.
      last = world->TranslationalKineticEnergy();
      peak = std::max(peak, last);
    }
  }
  ASSERT_GT(peak, 0.0);
  EXPECT_LT(last, 1e-6 * peak) << "peak " << peak << " J, final " << last << " J";
  // At rest the walls together carry the whole weight (floor and side-wall friction).
  double weight = 0.0;
  for (Index b = 0; b < world->bodies().size(); ++b) weight += world->bodies().mass[b] * 9.81;
  Vec3 on_walls = Vec3::Zero();
  for (const Vec3& f : world->wall_forces()) on_walls += f;
  // (Residual contact oscillations of ~1e-5 m/s leave accelerations of ~1e-3 g.)
  EXPECT_NEAR(on_walls.z(), -weight, 2e-3 * weight);
  EXPECT_LT(on_walls.head<2>().norm(), 2e-3 * weight);
}

// Each specialised kernel equals the general kernel on a scene where the term it drops is zero.
struct KernelCase {
  const char* name;
  double friction;
  bool gravity;
  bool rolling_enabled;  // rolling resistance switched on, with μr = 0
};

class Specialisation : public ::testing::TestWithParam<KernelCase> {};

TEST_P(Specialisation, EqualsGeneralPath) {
  const KernelCase c = GetParam();
  SceneDescription scene = SmallBed(200, 8e-3);
  scene.materials[0].friction = c.friction;
  if (!c.gravity) scene.gravity.setZero();
  scene.rolling_resistance = c.rolling_enabled;
  std::mt19937 rng(3);
  std::normal_distribution<double> n01(0.0, 0.3);
  for (SphereSpec& s : scene.spheres) s.velocity = Vec3(n01(rng), n01(rng), n01(rng) - 0.5);
  auto special = BuildWorld(scene);
  auto general = BuildWorld(scene);
  ASSERT_TRUE(special.ok() && general.ok());
  general->SelectKernels(/*force_general=*/true);
  EXPECT_NE(special->kernel_name(), general->kernel_name());
  size_t contact_samples = 0;
  for (int i = 0; i < 4000; ++i) {
    ASSERT_TRUE(special->Step().ok());
    ASSERT_TRUE(general->Step().ok());
    if (i % 50 == 0) contact_samples += special->Contacts().size();
  }
  const auto& a = special->bodies();
  const auto& b = general->bodies();
  for (Index i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << "body " << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << "body " << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << "body " << i;
  }
  EXPECT_GT(contact_samples, 100u);  // contacts did happen
}

INSTANTIATE_TEST_SUITE_P(Kernels, Specialisation,
                         ::testing::Values(KernelCase{"frictionless", 0.0, true, false},
                                           KernelCase{"no_gravity", 0.4, false, false},
                                           KernelCase{"frictionless_no_gravity", 0.0, false, false},
                                           KernelCase{"no_rolling", 0.4, true, true}),
                         [](const auto& p) { return std::string(p.param.name); });

// The batched (SIMD) contact law gives the scalar law's numbers bit for bit
// (engine/physics/contact_batch.h), for every combination of terms, with two threads.
struct BatchCase {
  const char* name;
  double friction;
  double rolling_friction;
  bool limit_force;
  bool two_materials = false;  // every other sphere of a second material (no shared coefficients)
};

class BatchedLaw : public ::testing::TestWithParam<BatchCase> {};

TEST_P(BatchedLaw, BitwiseEqualsScalarLaw) {
  ForceScalarContacts(false);
  if (std::strcmp(ContactInstructionSet(), "scalar") == 0) {
    GTEST_SKIP() << "this CPU has no AVX2: only the scalar contact law runs here";
  }
  const BatchCase c = GetParam();
  SphereBedOptions o;  // a lattice with gaps of 0.1–0.2 mm: many collisions at once
  o.count = 1000;
  o.diameter_min = 1.9e-3;
  o.box_x = o.box_y = 20e-3;
  SceneDescription scene = MakeSphereBed(o);
  scene.materials[0].friction = c.friction;
  scene.materials[0].rolling_friction = c.rolling_friction;
  scene.rolling_resistance = c.rolling_friction > 0.0;
  scene.limit_force = c.limit_force;
  if (c.two_materials) {
    Material stiff = scene.materials[0];
    stiff.name = "stiff";
    stiff.youngs_modulus_pa *= 3.0;
    stiff.restitution = 0.6;
    stiff.friction = 0.25;
    scene.materials.push_back(stiff);
    for (size_t s = 0; s < scene.spheres.size(); s += 2) scene.spheres[s].material = 1;
  }
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 0.3);
  for (SphereSpec& s : scene.spheres) {
    s.velocity = Vec3(n01(rng), n01(rng), n01(rng) - 0.5);
    s.angular_velocity = Vec3(n01(rng), n01(rng), n01(rng)) * 100.0;
  }
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  size_t contact_samples = 0;
  auto run = [&](bool scalar) {
    ForceScalarContacts(scalar);
    auto world = BuildWorld(scene);
    EXPECT_TRUE(world.ok());
    for (int i = 0; i < 1000; ++i) {
      EXPECT_TRUE(world->Step().ok());
      if (i % 100 == 0) contact_samples += world->Contacts().size();
    }
    return std::move(*world);
  };
  World scalar = run(true);
  World batched = run(false);
  ForceScalarContacts(false);
  omp_set_num_threads(threads);
  const auto& a = scalar.bodies();
  const auto& b = batched.bodies();
  for (Index i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << "body " << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << "body " << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << "body " << i;
  }
  const auto ca = scalar.Contacts();
  const auto cb = batched.Contacts();
  ASSERT_EQ(ca.size(), cb.size());
  EXPECT_GT(contact_samples, 2000u) << contact_samples;  // the comparison covers many contacts
  for (size_t k = 0; k < ca.size(); ++k) {
    ASSERT_EQ(ca[k].normal_force, cb[k].normal_force) << "contact " << k;
    ASSERT_EQ(ca[k].tangential_force, cb[k].tangential_force) << "contact " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, BatchedLaw,
                         ::testing::Values(BatchCase{"friction", 0.4, 0.0, false},
                                           BatchCase{"frictionless", 0.0, 0.0, false},
                                           BatchCase{"rolling", 0.4, 0.1, false},
                                           BatchCase{"limit_force_rolling", 0.4, 0.1, true},
                                           BatchCase{"two_materials", 0.4, 0.1, false, true}),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(NeighborList, MatchesBruteForcePairsWithinSkin) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int i = 0; i < 3000; ++i) {
    x.emplace_back(0.02 * u(rng), 0.02 * u(rng), 0.05 * u(rng));
    r.push_back(0.5e-3 + 0.5e-3 * u(rng));
  }
  const double skin = 0.2e-3;
  NeighborList list;
  list.Build(x.data(), r.data(), nullptr, static_cast<Index>(x.size()), skin);
  std::vector<std::pair<Index, Index>> brute, listed;
  for (Index i = 0; i < 3000; ++i) {
    for (Index j = i + 1; j < 3000; ++j) {
      const double cut = r[i] + r[j] + skin;
      if ((x[i] - x[j]).squaredNorm() < cut * cut) brute.emplace_back(i, j);
    }
  }
  for (Index k = 0; k < list.pair_count(); ++k) listed.emplace_back(list.first()[k], list.partner()[k]);
  EXPECT_EQ(listed, brute);
  // The transposed index lists each pair once under its second sphere.
  size_t transposed = 0;
  for (Index s = 0; s < 3000; ++s) {
    for (Index c = list.col_start()[s]; c < list.col_start()[s + 1]; ++c) {
      EXPECT_EQ(list.partner()[list.col_pair()[c]], s);
      ++transposed;
    }
  }
  EXPECT_EQ(transposed, listed.size());
}

// Clump members: the broad phase on bodies' bounding spheres must list exactly the brute-force
// pairs of different bodies, for any thread count, including a body whose members are not
// consecutive (two runs) and free spheres among the clumps.
TEST(NeighborList, BodyBroadPhaseListsExactlyThePairsOfDifferentBodies) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<Index> body;
  Index b = 0;
  for (int c = 0; c < 300; ++c, ++b) {
    const Vec3 centre(0.012 * u(rng), 0.012 * u(rng), 0.012 * u(rng));
    const int members = c % 7 == 0 ? 1 : 2 + c % 12;  // free spheres among clumps
    for (int m = 0; m < members; ++m) {
      x.push_back(centre + 0.8e-3 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
      r.push_back(0.1e-3 + 0.4e-3 * u(rng));
      body.push_back(b);
    }
  }
  body[body.size() - 1] = 0;  // a member of body 0 far from its first run
  const Index n = static_cast<Index>(x.size());
  const double skin = 0.1e-3;
  std::vector<std::pair<Index, Index>> brute;
  for (Index i = 0; i < n; ++i) {
    for (Index j = i + 1; j < n; ++j) {
      const double cut = r[i] + r[j] + skin;
      if (body[i] != body[j] && (x[i] - x[j]).squaredNorm() < cut * cut) brute.emplace_back(i, j);
    }
  }
  ASSERT_GT(brute.size(), 1000u);
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    NeighborList list;
    list.Build(x.data(), r.data(), body.data(), n, skin);
    std::vector<std::pair<Index, Index>> listed;
    for (Index k = 0; k < list.pair_count(); ++k) {
      listed.emplace_back(list.first()[k], list.partner()[k]);
    }
    EXPECT_EQ(listed, brute) << threads << " threads";
    size_t transposed = 0;
    for (Index s = 0; s < n; ++s) transposed += list.col_start()[s + 1] - list.col_start()[s];
    EXPECT_EQ(transposed, listed.size());
  }
  omp_set_num_threads(omp_get_num_procs());
}

// The tangential history of a member pair survives a rebuild on the body broad phase.
TEST(NeighborList, BodyBroadPhaseCarriesTangentialHistory) {
  // Two 2-member bodies side by side and a third far away that comes close.
  std::vector<Vec3> x = {Vec3(0, 0, 0),      Vec3(1e-3, 0, 0), Vec3(2.95e-3, 0, 0),
                         Vec3(3.95e-3, 0, 0), Vec3(0, 9e-3, 0), Vec3(1e-3, 9e-3, 0)};
  std::vector<double> r(6, 1e-3);
  std::vector<Index> body = {0, 0, 1, 1, 2, 2};
  NeighborList list;
  list.Build(x.data(), r.data(), body.data(), 6, 0.1e-3);
  ASSERT_EQ(list.pair_count(), 1);  // member 1 – member 2
  ASSERT_EQ(list.first()[0], 1);
  ASSERT_EQ(list.partner()[0], 2);
  list.shear()[0] = Vec3(1, 2, 3);
  x[4] = Vec3(0, 1.95e-3, 0);  // body 2 arrives above body 0
  x[5] = Vec3(1e-3, 1.95e-3, 0);
  list.Build(x.data(), r.data(), body.data(), 6, 0.1e-3);
  std::vector<std::pair<Index, Index>> listed;
  for (Index k = 0; k < list.pair_count(); ++k) {
    listed.emplace_back(list.first()[k], list.partner()[k]);
    if (list.first()[k] == 1 && list.partner()[k] == 2) EXPECT_EQ(list.shear()[k], Vec3(1, 2, 3));
    else EXPECT_EQ(list.shear()[k], Vec3::Zero());
  }
  const std::vector<std::pair<Index, Index>> expected = {{0, 4}, {1, 2}, {1, 5}};
  EXPECT_EQ(listed, expected);
}

TEST(NeighborList, RebuildCarriesTangentialHistoryOfSurvivingPairs) {
  std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(1.9e-3, 0, 0), Vec3(0, 1.9e-3, 0)};
  std::vector<double> r = {1e-3, 1e-3, 1e-3};
  NeighborList list;
  list.Build(x.data(), r.data(), nullptr, 3, 0.1e-3);
  ASSERT_EQ(list.pair_count(), 2);  // (0,1) (0,2); (1,2) are 2.69 mm apart
  list.shear()[0] = Vec3(1, 2, 3);
  list.shear()[1] = Vec3(4, 5, 6);
  x[2] = Vec3(0, 10e-3, 0);  // sphere 2 leaves
  list.Build(x.data(), r.data(), nullptr, 3, 0.1e-3);
  ASSERT_EQ(list.pair_count(), 1);
  EXPECT_EQ(list.shear()[0], Vec3(1, 2, 3));
}

TEST(Walls, PlateEdgeContactPushesRadiallyAndWallForceBalancesSpheres) {
  Wall plate;
  plate.name = "plate";
  plate.kind = WallKind::kPlate;
  plate.point = Vec3::Zero();
  plate.normal = Vec3::UnitZ();
  plate.axis_u = Vec3::UnitX();
  plate.half_u = 5e-3;
  plate.half_v = 5e-3;
  const double r = 1e-3;
  // Sphere beyond the +x edge, slightly below the plate plane: touches the edge.
  const Vec3 centre(5e-3 + 0.6e-3, 0, -0.6e-3);
  const auto touch = TouchWall(plate, centre, r);
  ASSERT_TRUE(touch.has_value());
  EXPECT_NEAR(touch->distance, std::sqrt(0.72) * 1e-3, 1e-15);
  EXPECT_NEAR(touch->normal.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(touch->normal.z(), -std::sqrt(0.5), 1e-12);
  // Far outside in-plane: no contact even though the height is small.
  EXPECT_FALSE(TouchWall(plate, Vec3(8e-3, 0, 0.1e-3), r).has_value());

  WorldSettings ws;
  ws.time_step = 1e-7;
  World world = MakeWorld({PaperMaterial()},
                          {{centre}, {Vec3(0, 0, 0.9e-3)}, {Vec3(2e-3, 1e-3, -0.95e-3)}}, {plate}, ws);
  world.UpdateNeighbors();
  world.ComputeForces();
  Vec3 on_spheres = Vec3::Zero();
  for (const Vec3& f : world.bodies().force) on_spheres += f;
  EXPECT_LT((world.wall_forces()[0] + on_spheres).norm(), 1e-12 * on_spheres.norm());
  EXPECT_GT(on_spheres.norm(), 0.0);
}

TEST(TimeStep, RayleighTimeOfThePaperMaterial) {
  // r = 0.5 mm, ρ = 2600 kg/m³, E = 5e7 Pa, ν = 0.15: G = E/2.3, t_R = π r √(ρ/G)/0.901065.
  const double g = 5e7 / 2.3;
  const double expected = M_PI * 0.5e-3 * std::sqrt(2600.0 / g) / (0.1631 * 0.15 + 0.8766);
  EXPECT_DOUBLE_EQ(RayleighTime(0.5e-3, 2600.0, 5e7, 0.15), expected);
  EXPECT_NEAR(expected, 1.906e-5, 0.001e-5);
}

TEST(TimeStep, DefaultIsTenthOfSmallestRayleighTimeAndTooLargeIsRefused) {
  SceneDescription scene = SmallBed(50, 8e-3);
  auto dt = ChooseTimeStep(scene);
  ASSERT_TRUE(dt.ok());
  EXPECT_DOUBLE_EQ(dt->fraction, 0.1);
  double r_min = 1.0;
  for (const auto& s : scene.spheres) r_min = std::min(r_min, s.radius);
  EXPECT_DOUBLE_EQ(dt->rayleigh_time, RayleighTime(r_min, 2600.0, 5e7, 0.15));

  scene.time_step = 0.5 * dt->rayleigh_time;
  auto refused = ChooseTimeStep(scene);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("time_step.dt_s"), std::string::npos);
  EXPECT_NE(refused.status().message().find("force"), std::string::npos);
  scene.force_time_step = true;
  EXPECT_TRUE(ChooseTimeStep(scene).ok());
}

TEST(BlowUp, ForcedHugeTimeStepStopsWithAnErrorNamingStepAndBody) {
  SceneDescription scene = SmallBed(100, 8e-3);
  auto dt = ChooseTimeStep(scene);
  ASSERT_TRUE(dt.ok());
  // Overlapping start and a step of 20 Rayleigh times: the integration explodes.
  for (SphereSpec& s : scene.spheres) s.position.z() *= 0.6;
  scene.time_step = 20.0 * dt->rayleigh_time;
  scene.force_time_step = true;
  auto world = BuildWorld(scene);
  ASSERT_TRUE(world.ok());
  Status failure;
  for (int i = 0; i < 10000 && failure.ok(); ++i) failure = world->Step();
  ASSERT_FALSE(failure.ok());
  EXPECT_EQ(failure.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(failure.message().find("step"), std::string::npos);
  EXPECT_NE(failure.message().find("body"), std::string::npos);
}

}  // namespace
}  // namespace graindem

namespace graindem {
namespace {

TEST(Checkpoint, RestoredWorldContinuesBitForBit) {
  SceneDescription scene = SmallBed(300, 8e-3);
  std::mt19937 rng(9);
  std::normal_distribution<double> n01(0.0, 0.3);
  for (SphereSpec& s : scene.spheres) {
    s.position *= 0.95;
    s.velocity = Vec3(n01(rng), n01(rng), n01(rng) - 0.5);
  }
  scene.walls[0].velocity = Vec3(0, 0, 0.01);  // a moving wall
  auto original = BuildWorld(scene);
  ASSERT_TRUE(original.ok());
  for (int i = 0; i < 6000; ++i) ASSERT_TRUE(original->Step().ok());
  const WorldState saved = original->ExportState();
  EXPECT_GT(saved.pair_i.size() + saved.wall_sphere.size(), 10u);  // there is history to carry
  auto restored = BuildWorld(scene);
  ASSERT_TRUE(restored.ok());
  ASSERT_TRUE(restored->ImportState(saved).ok());
  for (int i = 0; i < 1500; ++i) {
    ASSERT_TRUE(original->Step().ok());
    ASSERT_TRUE(restored->Step().ok());
  }
  EXPECT_EQ(restored->step_count(), original->step_count());
  EXPECT_EQ(restored->time(), original->time());
  for (Index b = 0; b < original->bodies().size(); ++b) {
    ASSERT_EQ(restored->bodies().position[b], original->bodies().position[b]) << "body " << b;
    ASSERT_EQ(restored->bodies().angular_velocity[b], original->bodies().angular_velocity[b]);
  }
  EXPECT_EQ(restored->wall_forces()[0], original->wall_forces()[0]);

  WorldState wrong = saved;
  wrong.position.pop_back();
  EXPECT_EQ(restored->ImportState(wrong).code(), StatusCode::kInvalidArgument);

  // A state of other bodies (here: the same count, two of them swapped) is refused by name.
  Bodies swapped_bodies = restored->bodies();
  MemberSpheres swapped_members = restored->members();
  ASSERT_GE(swapped_bodies.size(), 2);
  ASSERT_NE(swapped_members.radius[0], swapped_members.radius[1]);
  std::swap(swapped_members.radius[0], swapped_members.radius[1]);
  std::swap(swapped_bodies.mass[0], swapped_bodies.mass[1]);
  std::swap(swapped_bodies.inertia[0], swapped_bodies.inertia[1]);
  World other(restored->materials(), swapped_bodies, swapped_members, restored->walls(),
              restored->settings());
  const Status refused = other.ImportState(saved);
  EXPECT_EQ(refused.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(refused.message().find("other bodies"), std::string::npos) << refused.message();
}

}  // namespace
}  // namespace graindem
