// End to end: `graindem templates list | get | create | delete` (the real client) against a real
// graindemd on a free loopback port, with its built-in library (10 NIST sand particles and the
// plain sphere). Created templates are small (at most 8 member spheres, icosphere level 3).
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/e2e/server_process.h"
#include "tests/support/test_dir.h"

namespace graindem::testing {
namespace {

namespace fs = std::filesystem;

const std::string kBuiltin = "templates/ma106a-1-fine-anm-00003";
const std::string kShFile = std::string(GRAINDEM_SOURCE_DIR) +
                            "/data/nist-sand-sh/MA106A-1-fine/MA106A-1-fine-anm-00003.dat";

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The last line of `output` that starts with '{': the JSON the client printed.
std::string JsonLine(const std::string& output) {
  std::string found, line;
  std::istringstream in(output);
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '{') found = line;
  }
  return found;
}

template <class Message>
Message FromJson(const std::string& output) {
  Message m;
  const std::string json = JsonLine(output);
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &m).ok()) << output;
  return m;
}

class TemplatesCliE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshTestDir("graindem_tcli_");
    server_ = std::make_unique<ServerProcess>((dir_ / "data").string(), std::vector<std::string>{});
    ASSERT_TRUE(server_->Start()) << server_->log();
  }
  void TearDown() override {
    server_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }
  CliResult Templates(const std::string& args) const {
    return RunClient("templates " + args + " --server " + server_->address());
  }
  v1::ShapeTemplate GetByStub(const std::string& name) const {
    grpc::ClientContext ctx;
    v1::GetTemplateRequest req;
    req.set_name(name);
    v1::ShapeTemplate t;
    EXPECT_TRUE(server_->Templates()->GetTemplate(&ctx, req, &t).ok()) << name;
    return t;
  }

  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
};

TEST_F(TemplatesCliE2E, ListShowsTheBuiltInLibraryAndThePlainSphereOverEveryPage) {
  const CliResult table = Templates("list");
  ASSERT_EQ(table.exit_code, 0) << table.output;
  EXPECT_TRUE(Contains(table.output, "d_eq [mm]")) << table.output;
  EXPECT_TRUE(Contains(table.output, "\n11 templates\n")) << table.output;
  EXPECT_TRUE(Contains(table.output, kBuiltin)) << table.output;
  EXPECT_TRUE(Contains(table.output, "builtin:nist-sand.h5")) << table.output;
  EXPECT_TRUE(Contains(table.output, "templates/sphere ")) << table.output;
  // 11 rows besides the header and the count line.
  EXPECT_EQ(std::count(table.output.begin(), table.output.end(), '\n'), 13) << table.output;

  // Pages of 3: four calls, one JSON document with all of them, as the stub sees them.
  const CliResult json = Templates("list --page-size 3 --json");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const auto all = FromJson<v1::ListTemplatesResponse>(json.output);
  ASSERT_EQ(all.templates_size(), 11) << json.output;
  EXPECT_EQ(all.total_size(), 11);
  EXPECT_EQ(all.templates(0).name(), kBuiltin);
  EXPECT_EQ(all.templates(10).name(), "templates/sphere");
  EXPECT_EQ(all.templates(10).kind(), v1::TEMPLATE_KIND_SPHERE);
  for (const v1::ShapeTemplate& t : all.templates()) EXPECT_EQ(t.spheres_size(), 0) << t.name();

  const CliResult full = Templates("list --full --json");
  ASSERT_EQ(full.exit_code, 0) << full.output;
  const auto with_spheres = FromJson<v1::ListTemplatesResponse>(full.output);
  ASSERT_EQ(with_spheres.templates_size(), 11);
  for (const v1::ShapeTemplate& t : with_spheres.templates()) {
    EXPECT_EQ(t.spheres_size(), t.sphere_count()) << t.name();
  }
}

TEST_F(TemplatesCliE2E, GetShowsEveryFieldOfABuiltInTemplate) {
  const v1::ShapeTemplate expected = GetByStub(kBuiltin);
  ASSERT_GT(expected.sphere_count(), 1);
  // With or without the "templates/" prefix; JSON doubles round-trip exactly.
  for (const std::string& name : {kBuiltin, kBuiltin.substr(10)}) {
    const CliResult json = Templates("get " + name + " --json");
    ASSERT_EQ(json.exit_code, 0) << json.output;
    const auto got = FromJson<v1::ShapeTemplate>(json.output);
    EXPECT_EQ(got.SerializeAsString(), expected.SerializeAsString()) << json.output;
  }
  const CliResult text = Templates("get " + kBuiltin.substr(10));
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_TRUE(Contains(text.output, "library:                     builtin:nist-sand.h5"))
      << text.output;
  EXPECT_TRUE(Contains(text.output, "member spheres:              " +
                                        std::to_string(expected.sphere_count()) + "\n"))
      << text.output;
  EXPECT_TRUE(Contains(text.output, "principal moments per unit density [m^5]:")) << text.output;
  EXPECT_TRUE(Contains(text.output, "volume [m^3]:")) << text.output;
  EXPECT_TRUE(Contains(text.output, "radius [mm]")) << text.output;
  char d_eq[64];
  std::snprintf(d_eq, sizeof d_eq, "equivalent diameter [mm]:    %.6f\n",
                1e3 * expected.equivalent_diameter_m());
  EXPECT_TRUE(Contains(text.output, d_eq)) << text.output;

  const CliResult missing = Templates("get no-such-grain");
  EXPECT_EQ(missing.exit_code, 3) << missing.output;
  EXPECT_TRUE(Contains(missing.output, "NOT_FOUND")) << missing.output;
}

TEST_F(TemplatesCliE2E, CreateFromShCoefficientsThenTakenIdThenDelete) {
  const CliResult made =
      Templates("create --id grain-a --sh " + kShFile + " --max-spheres 8 --level 3 --watch");
  ASSERT_EQ(made.exit_code, 0) << made.output << server_->log();
  EXPECT_TRUE(Contains(made.output, "SUCCEEDED")) << made.output;
  EXPECT_TRUE(Contains(made.output, "templates: templates/grain-a\n")) << made.output;
  EXPECT_TRUE(Contains(made.output, "templates/grain-a ")) << made.output;
  EXPECT_TRUE(Contains(made.output, "  created\n")) << made.output;
  // The job, as `graindem status` shows it: the template library file and the templates made.
  const std::string job = made.output.substr(0, made.output.find(' '));
  ASSERT_EQ(job.rfind("jobs/", 0), 0u) << made.output;
  const CliResult status = RunClient("status " + job + " --server " + server_->address());
  ASSERT_EQ(status.exit_code, 0) << status.output;
  EXPECT_TRUE(Contains(status.output, "SUCCEEDED")) << status.output;
  EXPECT_TRUE(Contains(status.output, "result: templates.h5, ")) << status.output;
  EXPECT_TRUE(Contains(status.output, "templates: templates/grain-a\n")) << status.output;

  const CliResult json = Templates("get grain-a --json");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const auto created = FromJson<v1::ShapeTemplate>(json.output);
  EXPECT_EQ(created.library(), "created");
  EXPECT_EQ(created.kind(), v1::TEMPLATE_KIND_CLUMP);
  EXPECT_GE(created.sphere_count(), 1);
  EXPECT_LE(created.sphere_count(), 8);
  EXPECT_EQ(created.spheres_size(), created.sphere_count());
  // The same surface as the built-in template (degree 15, millimetres): the same exact volume,
  // whatever the filling.
  const v1::ShapeTemplate builtin = GetByStub(kBuiltin);
  EXPECT_NEAR(created.volume_m3(), builtin.volume_m3(), 1e-9 * builtin.volume_m3());
  EXPECT_NEAR(created.principal_moment_1_m5(), builtin.principal_moment_1_m5(),
              1e-9 * builtin.principal_moment_1_m5());

  const CliResult listed = Templates("list");
  EXPECT_TRUE(Contains(listed.output, "\n12 templates\n")) << listed.output;

  const CliResult taken = Templates("create --id grain-a --sh " + kShFile + " --max-spheres 8");
  EXPECT_EQ(taken.exit_code, 2) << taken.output;
  EXPECT_TRUE(Contains(taken.output, "ALREADY_EXISTS")) << taken.output;
  EXPECT_TRUE(Contains(taken.output, "spec.template_build.template_id")) << taken.output;

  const CliResult deleted = Templates("delete templates/grain-a");
  ASSERT_EQ(deleted.exit_code, 0) << deleted.output;
  EXPECT_TRUE(Contains(deleted.output, "templates/grain-a deleted")) << deleted.output;
  const CliResult gone = Templates("get grain-a");
  EXPECT_EQ(gone.exit_code, 3) << gone.output;
  EXPECT_TRUE(Contains(gone.output, "NOT_FOUND")) << gone.output;
  const CliResult again = Templates("delete grain-a");
  EXPECT_EQ(again.exit_code, 3) << again.output;

  for (const std::string& name : {kBuiltin, std::string("sphere")}) {
    const CliResult refused = Templates("delete " + name);
    EXPECT_EQ(refused.exit_code, 4) << refused.output;
    EXPECT_TRUE(Contains(refused.output, "FAILED_PRECONDITION")) << refused.output;
  }
  EXPECT_TRUE(Contains(Templates("list").output, "\n11 templates\n"));
}

TEST_F(TemplatesCliE2E, VirtualSandMakesNumberedTemplates) {
  const CliResult made =
      Templates("create --id sand --virtual-sand 2 --max-spheres 6 --level 3 --watch");
  ASSERT_EQ(made.exit_code, 0) << made.output << server_->log();
  EXPECT_TRUE(Contains(made.output, "templates: templates/sand-001 templates/sand-002\n"))
      << made.output;
  for (const char* name : {"templates/sand-001", "templates/sand-002"}) {
    const v1::ShapeTemplate t = GetByStub(name);
    EXPECT_EQ(t.library(), "created") << name;
    EXPECT_GE(t.sphere_count(), 1) << name;
    EXPECT_LE(t.sphere_count(), 6) << name;
    EXPECT_TRUE(Contains(t.source(), "virtual sand")) << t.source();
  }
  // Different particles.
  EXPECT_NE(GetByStub("templates/sand-001").volume_m3(),
            GetByStub("templates/sand-002").volume_m3());
  EXPECT_TRUE(Contains(Templates("list").output, "\n13 templates\n"));
}

// `submit --template builtin` names every clump template of the built-in library in the job
// spec (so the job records the shapes it used), beside any other template given.
TEST_F(TemplatesCliE2E, SubmitWithTheBuiltinLibraryNamesEachOfItsClumps) {
  const CliResult sub = RunClient(
      "submit --specimen --template builtin --template sphere --particles 12 --box-m "
      "0.006,0.006,0.02 --json --server " + server_->address());
  ASSERT_EQ(sub.exit_code, 0) << sub.output << server_->log();
  const auto job = FromJson<v1::Job>(sub.output);
  grpc::ClientContext ctx;
  v1::GetJobRequest req;
  req.set_name(job.name());
  v1::Job got;
  ASSERT_TRUE(server_->Jobs()->GetJob(&ctx, req, &got).ok()) << job.name();
  const auto& names = got.spec().specimen().template_names();
  ASSERT_EQ(names.size(), 11) << got.spec().DebugString();
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(GetByStub(names[k]).library(), "builtin:nist-sand.h5") << names[k];
    EXPECT_EQ(GetByStub(names[k]).kind(), v1::TEMPLATE_KIND_CLUMP) << names[k];
  }
  EXPECT_EQ(names[0], kBuiltin);
  EXPECT_EQ(names[10], "templates/sphere");
}

TEST_F(TemplatesCliE2E, CreateFromPointsFitsTheSurfaceOnTheServer) {
  // An ellipsoid with semi-axes 0.6, 0.5, 0.4 mm, sampled on a latitude-longitude grid.
  const std::string points = (dir_ / "grain.xyz").string();
  {
    std::ofstream out(points);
    out << "# x y z [mm]\n";
    for (int i = 0; i < 20; ++i) {
      const double theta = std::numbers::pi * (i + 0.5) / 20.0;
      for (int j = 0; j < 40; ++j) {
        const double phi = 2.0 * std::numbers::pi * j / 40.0;
        out << 0.6 * std::sin(theta) * std::cos(phi) << ' ' << 0.5 * std::sin(theta) * std::sin(phi)
            << ' ' << 0.4 * std::cos(theta) << '\n';
      }
    }
  }
  const CliResult made = Templates("create --id ellipsoid --points " + points +
                                   " --degree 6 --max-spheres 8 --level 3 --watch");
  ASSERT_EQ(made.exit_code, 0) << made.output << server_->log();
  const v1::ShapeTemplate t = GetByStub("templates/ellipsoid");
  // The fit of the sampled surface: the ellipsoid's volume 4/3 π a b c within 1 %.
  const double volume = 4.0 / 3.0 * std::numbers::pi * 0.6e-3 * 0.5e-3 * 0.4e-3;
  EXPECT_NEAR(t.volume_m3(), volume, 0.01 * volume);
  EXPECT_NEAR(t.elongation(), 0.5 / 0.6, 0.02);
  EXPECT_NEAR(t.flatness(), 0.4 / 0.5, 0.02);
}

TEST_F(TemplatesCliE2E, BadFlagsExitTwoNamingTheFlag) {
  struct Case {
    std::string args;
    int exit_code;
    std::string expected;
  };
  const Case cases[] = {
      {"create --id x", 2, "--sh"},
      {"create --sh " + kShFile, 2, "--id"},
      {"create --id x --sh " + kShFile + " --virtual-sand 2", 2, "--virtual-sand"},
      {"create --id x --sh " + kShFile + " --dmin 1.5", 2, "--dmin"},
      {"create --id x --sh " + kShFile + " --pmax 0", 2, "--pmax"},
      {"create --id x --sh " + kShFile + " --max-spheres many", 2, "--max-spheres"},
      {"create --id x --sh " + kShFile + " --level 9", 2, "--level"},
      {"create --id x --sh /no/such/file.dat", 2, "--sh"},
      {"create --id x --sh " + kShFile + " --from " + kBuiltin, 2, "--from"},
      {"create --id x --virtual-sand 2 --length-unit 1e-6", 2, "--length-unit"},
      {"create --id x --virtual-sand 2000", 2, "--virtual-sand"},
      {"list --page-size 0", 2, "--page-size"},
      {"list --bogus", 2, "--bogus"},
      {"get", 2, "name"},
      // Checked by the server: the field path of the request.
      {"create --id Bad_Id --sh " + kShFile, 2, "spec.template_build.template_id"},
      {"create --id x --virtual-sand 2 --from no-such-grain," + kBuiltin, 3,
       "spec.template_build.virtual_sand.source_templates[0]"},
      // The plain sphere exists but has no SH surface: FAILED_PRECONDITION.
      {"create --id x --virtual-sand 2 --from sphere," + kBuiltin, 4,
       "spec.template_build.virtual_sand.source_templates[0]"},
  };
  for (const Case& c : cases) {
    const CliResult r = Templates(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.output;
    EXPECT_TRUE(Contains(r.output, c.expected)) << c.args << "\n" << r.output;
  }
  const CliResult help = RunClient("templates create --help");
  EXPECT_EQ(help.exit_code, 0) << help.output;
  for (const char* flag : {"--sh", "--points", "--virtual-sand", "--from", "--max-spheres",
                           "--filling-seed", "--level", "--request-id", "--watch", "--server"}) {
    EXPECT_TRUE(Contains(help.output, flag)) << flag << "\n" << help.output;
  }
  // Nothing was made.
  EXPECT_TRUE(Contains(Templates("list").output, "\n11 templates\n"));
}

}  // namespace
}  // namespace graindem::testing
