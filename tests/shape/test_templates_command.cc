// `graindem templates build|show` end to end: arguments parsed by CLI11, templates built from
// the bundled NIST files, the library written and shown again.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "client/templates_command.h"
#include "engine/io/template_library.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

std::string Capture(const std::function<int(std::FILE*)>& run, int* code) {
  std::FILE* f = std::tmpfile();
  *code = run(f);
  std::rewind(f);
  std::string text;
  char buf[4096];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  return text;
}

TEST(TemplatesCommand, ParsesTheBuildCommandLine) {
  CLI::App app;
  client::TemplatesCommand templates(app);
  const std::string out = ::testing::TempDir() + "/cli-library.h5";
  std::vector<std::string> args = {"graindem", "templates", "build", testing::NistFolder(), "--method", "paper", "--dmin", "0.1",
                                   "--rmin", "0.2", "--pmax", "0.3", "--order", "largest_first",
                                   "--level", "3", "-o", out, "--limit", "2", "--samples", "1024",
                                   "--no-progress"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ASSERT_NO_THROW(app.parse(static_cast<int>(argv.size()), argv.data()));
  EXPECT_TRUE(templates.Selected());
  EXPECT_EQ(templates.Run(), 0);
  const auto library = ReadTemplateLibrary(out);
  ASSERT_TRUE(library.ok()) << library.status().message();
  ASSERT_EQ(library->size(), 2u);
  EXPECT_EQ(library->front().name, "MA106A-1-fine-anm-00003");
  EXPECT_EQ(library->front().method, FillingMethod::kPaper);
  EXPECT_EQ(library->front().filling.d_min, 0.1);
  EXPECT_EQ(library->front().filling.order, FillingOrder::kLargestFirst);
  EXPECT_EQ(library->front().mesh_level, 3);
}

int ParseAndRun(std::vector<std::string> args) {
  CLI::App app;
  client::TemplatesCommand templates(app);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return templates.Run();
}

TEST(TemplatesCommand, OptimizedIsTheDefaultAndItsKnobsReachTheLibrary) {
  const std::string out = ::testing::TempDir() + "/cli-optimized.h5";
  EXPECT_EQ(ParseAndRun({"graindem", "templates", "build", testing::NistFile("00003"), "--max-spheres", "12",
                         "--rmin", "0.2", "--protrusion", "0.05", "--voxels", "10", "--iterations", "40",
                         "--seed", "3", "--samples", "1024", "--no-progress", "-o", out}),
            0);
  const auto library = ReadTemplateLibrary(out);
  ASSERT_TRUE(library.ok()) << library.status().message();
  const ShapeTemplate& t = library->front();
  EXPECT_EQ(t.method, FillingMethod::kOptimized);
  EXPECT_EQ(t.optimized.max_spheres, 12);
  EXPECT_EQ(t.optimized.r_min, 0.2);
  EXPECT_EQ(t.optimized.protrusion, 0.05);
  EXPECT_EQ(t.optimized.voxels_per_radius, 10);
  EXPECT_EQ(t.optimized.seed, 3u);
  EXPECT_LE(t.spheres.size(), 12u);
  EXPECT_GE(t.fidelity.smallest_radius, 0.2 - 1e-12);
  EXPECT_TRUE(t.fidelity.measured);
}

TEST(TemplatesCommand, FillingFlagsOfTheOtherMethodOrOutOfRangeAreRefused) {
  const std::string out = ::testing::TempDir() + "/cli-refused.h5";
  const std::string in = testing::NistFile("00003");
  EXPECT_EQ(ParseAndRun({"graindem", "templates", "build", in, "--dmin", "0.1", "-o", out}), 2);
  EXPECT_EQ(ParseAndRun({"graindem", "templates", "build", in, "--method", "paper", "--protrusion", "0.1", "-o", out}), 2);
  EXPECT_EQ(ParseAndRun({"graindem", "templates", "build", in, "--max-spheres", "0", "-o", out}), 2);
  EXPECT_EQ(ParseAndRun({"graindem", "templates", "build", in, "--rmin", "0", "-o", out}), 2);
  EXPECT_EQ(ParseAndRun({"graindem", "templates", "build", in, "--protrusion", "-0.1", "-o", out}), 2);
  EXPECT_EQ(ParseAndRun({"graindem", "templates", "build", in, "--target-volume", "1.5", "-o", out}), 2);
  ShapeTemplateOptions shape;
  client::FillingFlags flags;
  CLI::App app;
  flags.Register(&app);
  std::vector<std::string> args = {"x", "--max-spheres", "-2"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  app.parse(static_cast<int>(argv.size()), argv.data());
  const Status s = flags.Apply(&shape);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--max-spheres = -2 is outside the allowed range [1, 1000]"), std::string::npos)
      << s.message();
}

TEST(TemplatesCommand, BuildPrintsTheTableAndShowReadsItBack) {
  client::TemplatesBuildOptions o;
  o.inputs = {testing::NistFile("00003"), testing::NistFile("00008")};
  o.output = ::testing::TempDir() + "/cli-table.h5";
  o.shape.mesh_level = 3;
  o.shape.clump_sampling.points_per_replica = 1024;
  o.progress = false;
  int code = -1;
  const std::string table = Capture([&](std::FILE* f) { return client::BuildTemplates(o, f); }, &code);
  EXPECT_EQ(code, 0);
  EXPECT_NE(table.find("MA106A-1-fine-anm-00008"), std::string::npos) << table;
  EXPECT_NE(table.find("2 templates, optimized filling: at most 30 spheres"), std::string::npos) << table;
  EXPECT_NE(table.find("IoU"), std::string::npos) << table;
  const std::string shown = Capture([&](std::FILE* f) { return client::ShowTemplateLibrary(o.output, f); }, &code);
  EXPECT_EQ(code, 0);
  EXPECT_EQ(shown, table.substr(0, table.find("wrote ")));
}

TEST(TemplatesCommand, ShowReadsAFormatOneLibraryAndMarksWhatItDidNotKeep) {
  int code = -1;
  const std::string shown = Capture(
      [&](std::FILE* f) {
        return client::ShowTemplateLibrary(std::string(GRAINDEM_SOURCE_DIR) + "/tests/shape/data/library-v1.h5", f);
      },
      &code);
  EXPECT_EQ(code, 0);
  EXPECT_NE(shown.find("MA106A-1-fine-anm-00003      paper"), std::string::npos) << shown;
  EXPECT_NE(shown.find("IoU -,"), std::string::npos) << shown;
  EXPECT_NE(shown.find("paper's filling: d_min 0.05"), std::string::npos) << shown;
}

TEST(TemplatesCommand, MissingInputAndBadFilesGiveErrorCodes) {
  client::TemplatesBuildOptions o;
  o.output = ::testing::TempDir() + "/never.h5";
  o.progress = false;
  o.inputs = {"/nonexistent/folder"};
  EXPECT_EQ(client::BuildTemplates(o, stdout), 3);
  const std::string empty = ::testing::TempDir() + "/empty-anm.dat";
  std::fclose(std::fopen(empty.c_str(), "w"));
  o.inputs = {empty};
  EXPECT_EQ(client::BuildTemplates(o, stdout), 2);  // nothing could be built
  o.inputs = {empty, testing::NistFile("00009")};
  o.shape.mesh_level = 2;
  o.shape.clump_sampling.points_per_replica = 512;
  EXPECT_EQ(client::BuildTemplates(o, stdout), 1);  // one built, one failed
  EXPECT_EQ(client::ShowTemplateLibrary(::testing::TempDir() + "/missing.h5", stdout), 3);
}

}  // namespace
}  // namespace graindem
