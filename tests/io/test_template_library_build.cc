// BuildTemplateLibrary, the one build of `graindem templates build` and graindemd's template
// jobs: templates in the recipes' order, checkpoints used in place of a build, a stop leaves no
// file, and the library on disk is what it returns.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/io/template_library.h"
#include "tests/shape/test_util.h"

namespace graindem {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("graindem_io_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A quick fill (the paper's method on a coarse mesh, few samples): tens of milliseconds.
TemplateLibraryBuildOptions Quick() {
  TemplateLibraryBuildOptions o;
  o.shape.mesh_level = 3;
  o.shape.method = FillingMethod::kPaper;
  o.shape.filling.p_max = 0.3;
  o.shape.clump_sampling.points_per_replica = 4096;
  o.shape.paper_monte_carlo.points_per_replica = 1250;
  return o;
}

std::vector<TemplateRecipe> TwoBalls() {
  return {{testing::SphereSurface(1e-3), "big", "analytic, r = 1 mm"},
          {testing::SphereSurface(0.6e-3), "small", "analytic, r = 0.6 mm"}};
}

TEST(TemplateLibraryBuild, UsesCheckpointsAndWritesWhatItReturns) {
  const fs::path dir = FreshDir("library_build");
  const std::string first = (dir / "first.h5").string();
  const auto all = BuildTemplateLibrary(TwoBalls(), first, Quick());
  ASSERT_TRUE(all.ok()) << all.status().message();
  ASSERT_EQ(all->templates.size(), 2u);
  EXPECT_EQ(all->templates[0].name, "big");
  EXPECT_EQ(all->templates[1].source, "analytic, r = 0.6 mm");
  EXPECT_EQ(all->resumed, 0u);

  // Again, with the first template "checkpointed": it is taken as it is, the second is built.
  TemplateLibraryBuildOptions o = Quick();
  ShapeTemplate marked = all->templates[0];
  marked.source = "checkpoint";
  o.resume = [&](size_t k) -> std::optional<ShapeTemplate> {
    if (k == 0) return marked;
    return std::nullopt;
  };
  std::vector<size_t> built;
  o.built = [&](size_t k, const ShapeTemplate&) {
    built.push_back(k);
    return Status::Ok();
  };
  std::vector<std::pair<size_t, size_t>> progress;
  o.progress = [&](size_t done, size_t total, const std::string&) {
    progress.emplace_back(done, total);
  };
  const std::string second = (dir / "second.h5").string();
  const auto again = BuildTemplateLibrary(TwoBalls(), second, o);
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_EQ(again->resumed, 1u);
  EXPECT_EQ(built, (std::vector<size_t>{1}));
  EXPECT_EQ(progress, (std::vector<std::pair<size_t, size_t>>{{1, 2}, {2, 2}}));
  auto read = ReadTemplateLibrary(second);
  ASSERT_TRUE(read.ok()) << read.status().message();
  ASSERT_EQ(read->size(), 2u);
  EXPECT_EQ((*read)[0].source, "checkpoint");
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ((*read)[k].name, again->templates[k].name);
    ASSERT_EQ((*read)[k].spheres.size(), again->templates[k].spheres.size());
    for (size_t s = 0; s < (*read)[k].spheres.size(); ++s) {
      EXPECT_EQ((*read)[k].spheres[s].center, again->templates[k].spheres[s].center);
      EXPECT_EQ((*read)[k].spheres[s].radius, again->templates[k].spheres[s].radius);
    }
  }
  // The second template is built the same way both times.
  EXPECT_EQ(again->templates[1].spheres.size(), all->templates[1].spheres.size());
  fs::remove_all(dir);
}

TEST(TemplateLibraryBuild, AStopOrAFailedCheckpointLeavesNoFile) {
  const fs::path dir = FreshDir("library_stop");
  const std::string path = (dir / "lib.h5").string();
  TemplateLibraryBuildOptions o = Quick();
  int asked = 0;
  o.stop = [&]() -> Status {
    return ++asked > 1 ? Status(StatusCode::kCancelled, "cancelled") : Status::Ok();
  };
  const auto stopped = BuildTemplateLibrary(TwoBalls(), path, o);
  EXPECT_EQ(stopped.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(asked, 2);  // before the first template and before the second
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  o = Quick();
  o.built = [](size_t, const ShapeTemplate&) { return Status(StatusCode::kInternal, "disk"); };
  EXPECT_EQ(BuildTemplateLibrary(TwoBalls(), path, o).status().code(), StatusCode::kInternal);
  EXPECT_FALSE(fs::exists(path));
  // Nothing to build: refused, nothing written.
  EXPECT_EQ(BuildTemplateLibrary({}, path, Quick()).status().code(),
            StatusCode::kFailedPrecondition);
  EXPECT_FALSE(fs::exists(path));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graindem
