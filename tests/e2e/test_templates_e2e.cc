// End to end: the Templates service of a real graindemd — the built-in library, CreateTemplate as
// a job (SH coefficients, point cloud, virtual sand), the new templates surviving a restart,
// DeleteTemplate and every refusal with its status code and field.
#include <gtest/gtest.h>
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/geometry/icosphere.h"
#include "engine/io/template_library.h"
#include "engine/shape/nist_sh_file.h"
#include "tests/e2e/server_process.h"
#include "tests/server/sphere_drop_scene.h"
#include "tests/support/test_dir.h"

namespace graindem::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char* kGrain = "MA106A-1-fine-anm-00003";
const char* kBuiltinGrain = "templates/ma106a-1-fine-anm-00003";

ShSurface NistGrain() {
  auto s = ReadNistShFile(std::string(GRAINDEM_SOURCE_DIR) + "/data/nist-sand-sh/MA106A-1-fine/" +
                          kGrain + ".dat");
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.value();
}

class TemplatesE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshTestDir("graindem_templates_e2e_");
  }
  void TearDown() override {
    server_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string Data() const { return (dir_ / "data").string(); }
  void StartServer(std::vector<std::string> args = {}) {
    server_ = std::make_unique<ServerProcess>(Data(), std::move(args));
    ASSERT_TRUE(server_->Start()) << server_->log();
  }
  // A small, quick clump: level-3 mesh, at most 8 spheres.
  static v1::TemplateBuildSpec ShSpec(const std::string& id) {
    v1::TemplateBuildSpec spec;
    spec.set_template_id(id);
    const ShSurface s = NistGrain();
    spec.mutable_spherical_harmonics()->set_degree(s.degree());
    for (double c : s.coefficients()) spec.mutable_spherical_harmonics()->add_coefficients_m(c);
    spec.mutable_clump()->set_max_spheres(8);
    spec.mutable_clump()->set_mesh_level(3);
    return spec;
  }
  grpc::Status Create(const v1::TemplateBuildSpec& spec, v1::Job* job) {
    grpc::ClientContext ctx;
    v1::CreateTemplateRequest req;
    *req.mutable_spec() = spec;
    return server_->Templates()->CreateTemplate(&ctx, req, job);
  }
  grpc::Status GetTemplate(const std::string& name, v1::ShapeTemplate* t) {
    grpc::ClientContext ctx;
    v1::GetTemplateRequest req;
    req.set_name(name);
    return server_->Templates()->GetTemplate(&ctx, req, t);
  }
  grpc::Status Delete(const std::string& name) {
    grpc::ClientContext ctx;
    v1::DeleteTemplateRequest req;
    req.set_name(name);
    google::protobuf::Empty e;
    return server_->Templates()->DeleteTemplate(&ctx, req, &e);
  }
  v1::Job WaitDone(const std::string& name, double seconds = 60.0) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    v1::Job job;
    for (;;) {
      grpc::ClientContext ctx;
      v1::GetJobRequest req;
      req.set_name(name);
      EXPECT_TRUE(server_->Jobs()->GetJob(&ctx, req, &job).ok());
      const bool done = job.state() == v1::SUCCEEDED || job.state() == v1::FAILED ||
                        job.state() == v1::CANCELLED;
      if (done || Clock::now() > deadline) return job;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  std::vector<std::string> Names() {
    grpc::ClientContext ctx;
    v1::ListTemplatesRequest req;
    req.set_page_size(1000);
    v1::ListTemplatesResponse resp;
    EXPECT_TRUE(server_->Templates()->ListTemplates(&ctx, req, &resp).ok());
    std::vector<std::string> names;
    for (const auto& t : resp.templates()) names.push_back(t.name());
    return names;
  }

  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
};

TEST_F(TemplatesE2E, ShCoefficientsBecomeATemplateThatSurvivesARestartAndCanBeDeleted) {
  StartServer();
  v1::Job job;
  ASSERT_TRUE(Create(ShSpec("grain-a"), &job).ok());
  EXPECT_EQ(job.kind(), v1::JOB_KIND_TEMPLATE);
  job = WaitDone(job.name());
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << job.error().message();
  ASSERT_EQ(job.result().template_names_size(), 1);
  EXPECT_EQ(job.result().template_names(0), "templates/grain-a");
  EXPECT_EQ(job.result().file_name(), "templates.h5");

  v1::ShapeTemplate made, builtin;
  ASSERT_TRUE(GetTemplate("templates/grain-a", &made).ok());
  ASSERT_TRUE(GetTemplate(kBuiltinGrain, &builtin).ok());
  EXPECT_EQ(made.library(), "created");
  EXPECT_EQ(made.kind(), v1::TEMPLATE_KIND_CLUMP);
  EXPECT_GE(made.sphere_count(), 1);
  EXPECT_LE(made.sphere_count(), 8);
  EXPECT_EQ(made.spheres_size(), made.sphere_count());  // FULL view by default
  EXPECT_NE(made.source().find("created by " + job.name()), std::string::npos) << made.source();
  // The optimised filling is the default, here and for the built-in library (at most 30 members),
  // and every template reports how closely its clump follows the grain.
  EXPECT_EQ(made.filling_method(), "optimized");
  EXPECT_EQ(builtin.filling_method(), "optimized");
  EXPECT_LE(builtin.sphere_count(), 30);
  for (const v1::ShapeTemplate* t : {&made, &builtin}) {
    EXPECT_TRUE(t->fidelity_measured()) << t->name();
    EXPECT_GT(t->clump_iou(), 0.5) << t->name();
    EXPECT_LE(t->clump_iou(), 1.0) << t->name();
    EXPECT_GT(t->surface_distance_grain_to_clump_r_eq(), 0.0) << t->name();
    EXPECT_GT(t->surface_distance_clump_to_grain_r_eq(), 0.0) << t->name();
    EXPECT_GT(t->smallest_member_radius_m(), 0.0) << t->name();
    EXPECT_GT(t->build_seconds(), 0.0) << t->name();
  }
  // The built-in clumps meet the first milestone of the optimised filling (8 % / 12 %).
  EXPECT_LT(std::abs(builtin.clump_volume_deviation()), 0.08);
  EXPECT_LT(builtin.clump_mean_moment_deviation(), 0.12);
  // The same surface: the exact (quadrature) volume and moments do not depend on the filling.
  EXPECT_NEAR(made.volume_m3(), builtin.volume_m3(), 1e-9 * builtin.volume_m3());
  EXPECT_NEAR(made.principal_moment_3_m5(), builtin.principal_moment_3_m5(),
              1e-9 * builtin.principal_moment_3_m5());
  // One file per created template in the data directory; the result file is the same library.
  const fs::path file = fs::path(Data()) / "templates" / "grain-a.h5";
  ASSERT_TRUE(fs::exists(file));
  auto lib = ReadTemplateLibrary(file.string());
  ASSERT_TRUE(lib.ok()) << lib.status().message();
  ASSERT_EQ(lib->size(), 1u);
  EXPECT_EQ(static_cast<int>(lib->front().spheres.size()), made.sphere_count());

  // A taken id is refused before any job is made; so is a second job for the same id.
  v1::Job again;
  grpc::Status s = Create(ShSpec("grain-a"), &again);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::ALREADY_EXISTS) << s.error_message();
  EXPECT_NE(s.error_message().find("spec.template_build.template_id"), std::string::npos);

  // Restart: the created template is read back from the data directory as "created".
  EXPECT_EQ(server_->Terminate(), 0);
  StartServer();
  ASSERT_TRUE(GetTemplate("templates/grain-a", &made).ok());
  EXPECT_EQ(made.library(), "created");

  ASSERT_TRUE(Delete("templates/grain-a").ok());
  s = GetTemplate("templates/grain-a", &made);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(Delete("templates/grain-a").error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(server_->Terminate(), 0);
  StartServer();
  EXPECT_EQ(GetTemplate("templates/grain-a", &made).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(TemplatesE2E, PointCloudAndVirtualSandMakeTemplates) {
  StartServer();
  // Surface points of the NIST grain on a level-4 icosphere of directions (2562 points).
  const ShSurface grain = NistGrain();
  v1::TemplateBuildSpec cloud;
  cloud.set_template_id("scanned");
  for (const Vec3& u : MakeUnitIcosphere(4).vertices) {
    const Vec3 p = grain.SurfacePoint(u);
    v1::Vector3* q = cloud.mutable_point_cloud()->add_points_m();
    q->set_x(p.x());
    q->set_y(p.y());
    q->set_z(p.z());
  }
  cloud.mutable_clump()->set_max_spheres(8);
  cloud.mutable_clump()->set_mesh_level(3);
  v1::Job job;
  ASSERT_TRUE(Create(cloud, &job).ok());
  job = WaitDone(job.name());
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << job.error().message();
  v1::ShapeTemplate fitted, builtin;
  ASSERT_TRUE(GetTemplate("templates/scanned", &fitted).ok());
  ASSERT_TRUE(GetTemplate(kBuiltinGrain, &builtin).ok());
  // A degree-15 fit of exact degree-15 surface points reproduces the surface.
  EXPECT_NEAR(fitted.volume_m3(), builtin.volume_m3(), 1e-3 * builtin.volume_m3());

  v1::TemplateBuildSpec sand;
  sand.set_template_id("virtual");
  sand.mutable_virtual_sand()->set_count(2);
  sand.mutable_virtual_sand()->set_seed(7);
  sand.mutable_clump()->set_max_spheres(6);
  sand.mutable_clump()->set_mesh_level(3);
  ASSERT_TRUE(Create(sand, &job).ok());
  job = WaitDone(job.name(), 120.0);
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << job.error().message();
  ASSERT_EQ(job.result().template_names_size(), 2);
  EXPECT_EQ(job.result().template_names(0), "templates/virtual-001");
  EXPECT_EQ(job.result().template_names(1), "templates/virtual-002");
  v1::ShapeTemplate a, b;
  ASSERT_TRUE(GetTemplate("templates/virtual-001", &a).ok());
  ASSERT_TRUE(GetTemplate("templates/virtual-002", &b).ok());
  EXPECT_NE(a.volume_m3(), b.volume_m3());  // two distinct particles
  EXPECT_NE(a.source().find("virtual sand particle 1 of 2"), std::string::npos) << a.source();
  EXPECT_NE(a.source().find(kBuiltinGrain), std::string::npos) << a.source();
  // Virtual sand of the paper's sand size: between the smallest and largest source (1–2 mm).
  EXPECT_GT(a.equivalent_diameter_m(), 0.8e-3);
  EXPECT_LT(a.equivalent_diameter_m(), 2.5e-3);
  EXPECT_EQ(Names().size(), 11u + 3u);
}

// An accepted template job is never lost: killed (SIGKILL) while it builds, it runs again after
// the restart and makes every template once, as an uninterrupted job does.
TEST_F(TemplatesE2E, ATemplateJobKilledMidwayFinishesAfterARestart) {
  StartServer({"--progress-interval", "0.001"});
  v1::TemplateBuildSpec sand;
  sand.set_template_id("lot");
  sand.mutable_virtual_sand()->set_count(12);
  sand.mutable_clump()->set_max_spheres(6);
  sand.mutable_clump()->set_mesh_level(3);
  v1::Job job;
  ASSERT_TRUE(Create(sand, &job).ok());
  // Wait until at least one template is built, then kill the server.
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  for (;;) {
    grpc::ClientContext ctx;
    v1::GetJobRequest req;
    req.set_name(job.name());
    v1::Job now;
    ASSERT_TRUE(server_->Jobs()->GetJob(&ctx, req, &now).ok());
    if (now.progress().step() >= 1 || now.state() == v1::SUCCEEDED) {
      job = now;
      break;
    }
    ASSERT_LT(Clock::now(), deadline) << "no template built within 60 s";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  server_->Kill();
  ASSERT_EQ(job.state(), v1::RUNNING) << "the job ended before the kill";
  ASSERT_LT(job.progress().step(), 12);
  StartServer();
  job = WaitDone(job.name(), 120.0);
  ASSERT_EQ(job.state(), v1::SUCCEEDED) << job.error().message() << server_->log();
  EXPECT_EQ(job.attempts(), 2);
  ASSERT_EQ(job.result().template_names_size(), 12);
  const std::vector<std::string> names = Names();
  EXPECT_EQ(names.size(), 11u + 12u);
  for (const std::string& n : job.result().template_names()) {
    EXPECT_EQ(std::count(names.begin(), names.end(), n), 1) << n;
  }
  int files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(Data()) / "templates")) {
    EXPECT_EQ(e.path().extension(), ".h5") << e.path();  // no temporary file left behind
    ++files;
  }
  EXPECT_EQ(files, 12);
}

TEST_F(TemplatesE2E, BadRequestsGetTheirCodeAndField) {
  StartServer();
  v1::Job job;
  auto expect = [&](const v1::TemplateBuildSpec& spec, grpc::StatusCode code, const std::string& field) {
    const grpc::Status s = Create(spec, &job);
    EXPECT_EQ(s.error_code(), code) << field << ": " << s.error_message();
    EXPECT_NE(s.error_message().find(field), std::string::npos) << s.error_message();
  };
  v1::TemplateBuildSpec spec = ShSpec("Bad_Id");
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.template_id");
  spec = ShSpec("sphere");  // the built-in plain sphere's id
  expect(spec, grpc::StatusCode::ALREADY_EXISTS, "spec.template_build.template_id");
  spec = ShSpec("ok");
  spec.mutable_spherical_harmonics()->mutable_coefficients_m()->RemoveLast();
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.spherical_harmonics.coefficients_m");
  spec = ShSpec("ok");
  spec.mutable_spherical_harmonics()->set_coefficients_m(0, -1e-4);
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.spherical_harmonics.coefficients_m[0]");
  spec = ShSpec("ok");
  spec.mutable_clump()->set_p_max(1.5);
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.clump.p_max");
  spec = ShSpec("ok");
  spec.mutable_clump()->set_method("best");
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.clump.method");
  spec = ShSpec("ok");
  spec.mutable_clump()->set_max_spheres(1001);
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.clump.max_spheres");
  spec = ShSpec("ok");
  spec.mutable_clump()->set_protrusion(0.7);
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.clump.protrusion");
  spec = ShSpec("ok");
  spec.mutable_clump()->set_target_volume_deviation(-0.1);
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.clump.target_volume_deviation");
  spec = ShSpec("ok");
  spec.mutable_clump()->set_d_min(0.1);  // a parameter of the paper's filling only
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.clump.d_min");
  spec = ShSpec("ok");
  spec.mutable_clump()->set_method("paper");
  spec.mutable_clump()->set_voxels_per_radius(12);  // a parameter of the optimised filling only
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.clump.voxels_per_radius");
  spec = ShSpec("ok");
  spec.mutable_clump()->set_mesh_level(9);
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.clump.mesh_level");
  spec = ShSpec("ok");
  spec.clear_spherical_harmonics();
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.source");
  spec.mutable_point_cloud()->add_points_m();
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.point_cloud.points_m");
  spec.clear_point_cloud();
  spec.mutable_virtual_sand()->add_source_templates("templates/no-such-grain");
  spec.mutable_virtual_sand()->add_source_templates(kBuiltinGrain);
  expect(spec, grpc::StatusCode::NOT_FOUND, "spec.template_build.virtual_sand.source_templates[0]");
  spec.mutable_virtual_sand()->set_source_templates(0, "templates/sphere");  // no SH surface
  expect(spec, grpc::StatusCode::FAILED_PRECONDITION, "spec.template_build.virtual_sand.source_templates[0]");
  spec.mutable_virtual_sand()->set_count(1001);
  expect(spec, grpc::StatusCode::INVALID_ARGUMENT, "spec.template_build.virtual_sand.count");

  EXPECT_EQ(Delete(kBuiltinGrain).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(Delete("templates/sphere").error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(Delete("templates/../jobs").error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Delete("templates/no-such-grain").error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Names().size(), 11u);  // nothing was made
}

TEST_F(TemplatesE2E, ATemplateNamedByAQueuedJobCannotBeDeleted) {
  StartServer({"--workers", "1"});
  v1::Job job;
  ASSERT_TRUE(Create(ShSpec("grain-b"), &job).ok());
  ASSERT_EQ(WaitDone(job.name()).state(), v1::SUCCEEDED);
  // The only worker is busy with a long scene, so the specimen job that names the template waits.
  SphereDropOptions drop;
  drop.spheres = 20;
  drop.duration_s = 1000.0;
  v1::SubmitJobRequest busy;
  busy.mutable_spec()->set_scene_json(SphereDropSceneJson(drop));
  v1::Job running, queued;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(server_->Jobs()->SubmitJob(&ctx, busy, &running).ok());
  }
  v1::SubmitJobRequest specimen;
  specimen.mutable_spec()->mutable_specimen()->add_template_names("templates/grain-b");
  specimen.mutable_spec()->mutable_specimen()->set_particle_count(20);
  {
    grpc::ClientContext ctx;
    const grpc::Status s = server_->Jobs()->SubmitJob(&ctx, specimen, &queued);
    ASSERT_TRUE(s.ok()) << s.error_message();
  }
  grpc::Status s = Delete("templates/grain-b");
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << s.error_message();
  EXPECT_NE(s.error_message().find(queued.name()), std::string::npos) << s.error_message();
  for (const v1::Job* j : {&queued, &running}) {
    grpc::ClientContext ctx;
    v1::CancelJobRequest req;
    req.set_name(j->name());
    v1::Job out;
    ASSERT_TRUE(server_->Jobs()->CancelJob(&ctx, req, &out).ok());
  }
  EXPECT_EQ(WaitDone(running.name()).state(), v1::CANCELLED);
  EXPECT_TRUE(Delete("templates/grain-b").ok());
  // A job naming a deleted template is refused at submission.
  {
    grpc::ClientContext ctx;
    v1::Job out;
    s = server_->Jobs()->SubmitJob(&ctx, specimen, &out);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND) << s.error_message();
  }
}

}  // namespace
}  // namespace graindem::testing
