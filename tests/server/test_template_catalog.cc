// The template catalog (server/jobs/template_catalog.h): what library files it serves under
// which names and paging; the server's catalog (server/server_template_catalog.h): which
// templates may be added and removed.
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "engine/io/template_library.h"
#include "server/jobs/template_catalog.h"
#include "server/jobs/template_to_proto.h"
#include "server/server_template_catalog.h"
#include "tests/support/test_dir.h"

namespace graindem::jobs {
namespace {

const std::string kLibrary = std::string(GRAINDEM_SOURCE_DIR) + "/tests/shape/data/library-v1.h5";

TEST(TemplateCatalog, AlwaysServesThePlainSphereOfOneMillimetre) {
  std::vector<std::string> log;
  const TemplateCatalog catalog({}, &log);
  EXPECT_EQ(catalog.size(), 1);
  const std::optional<v1::ShapeTemplate> s = catalog.Find("templates/sphere");
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->kind(), v1::TEMPLATE_KIND_SPHERE);
  // V = π d³/6, I = 2/5 V r² per unit density, for d = 1 mm.
  EXPECT_DOUBLE_EQ(s->volume_m3(), std::numbers::pi * 1e-9 / 6.0);
  EXPECT_DOUBLE_EQ(s->principal_moment_1_m5(), 0.4 * std::numbers::pi * 1e-9 / 6.0 * 0.25e-6);
  ASSERT_EQ(s->spheres_size(), 1);
  EXPECT_DOUBLE_EQ(s->spheres(0).radius_m(), 0.5e-3);
  EXPECT_FALSE(catalog.Find("templates/nothing").has_value());
  // No SH surface to make virtual sand from.
  EXPECT_EQ(catalog.Surface("templates/sphere").status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(catalog.Surface("templates/nothing").status().code(), StatusCode::kNotFound);
  EXPECT_TRUE(catalog.BuiltinClumps().empty());
}

TEST(TemplateCatalog, ServesALibraryFileUnderTemplateIdsWithItsFigures) {
  StatusOr<std::vector<ShapeTemplate>> file = ReadTemplateLibrary(kLibrary);
  ASSERT_TRUE(file.ok()) << file.status().message();
  ASSERT_FALSE(file->empty());
  std::vector<std::string> log;
  const TemplateCatalog catalog({{kLibrary, TemplateCatalog::Origin::kBuiltin}}, &log);
  EXPECT_EQ(catalog.size(), 1 + static_cast<int>(file->size()));
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find(std::to_string(file->size()) + " templates"), std::string::npos) << log[0];
  for (const ShapeTemplate& t : file.value()) {
    const std::string name = "templates/" + TemplateIdOf(t.name);
    const std::optional<v1::ShapeTemplate> p = catalog.Find(name);
    ASSERT_TRUE(p.has_value()) << name;
    EXPECT_EQ(p->kind(), v1::TEMPLATE_KIND_CLUMP);
    EXPECT_EQ(p->library(), "builtin:library-v1.h5");
    EXPECT_EQ(p->spheres_size(), static_cast<int>(t.spheres.size()));
    EXPECT_DOUBLE_EQ(p->volume_m3(), t.descriptors.volume);
    EXPECT_DOUBLE_EQ(p->principal_moment_3_m5(), t.particle_frame.moments[2]);
    EXPECT_TRUE(catalog.Surface(name).ok());
  }
  EXPECT_EQ(catalog.BuiltinClumps().size(), file->size());
}

TEST(TemplateCatalog, PagesGoInNameOrderAndSayWhetherMoreFollow) {
  const TemplateCatalog catalog({{kLibrary, TemplateCatalog::Origin::kServerLibrary}}, nullptr);
  const int total = catalog.size();
  ASSERT_GE(total, 2);
  std::vector<std::string> seen;
  std::string after;
  bool more = true;
  while (more) {
    const std::vector<v1::ShapeTemplate> page = catalog.Page(after, 1, false, &more);
    ASSERT_EQ(page.size(), 1u);
    EXPECT_EQ(page[0].spheres_size(), 0);  // not `full`
    if (!seen.empty()) {
      EXPECT_LT(seen.back(), page[0].name());
    }
    seen.push_back(page[0].name());
    after = page[0].name();
  }
  EXPECT_EQ(static_cast<int>(seen.size()), total);
  bool rest = true;
  EXPECT_EQ(static_cast<int>(catalog.Page("", 1000, true, &rest).size()), total);
  EXPECT_FALSE(rest);
}

TEST(TemplateCatalog, OnlyCreatedTemplatesAreAddedAndRemovedAndNamesAreNeverTakenTwice) {
  const auto dir = graindem::testing::FreshTestDir("graindem-catalog-");
  StatusOr<std::vector<ShapeTemplate>> file = ReadTemplateLibrary(kLibrary);
  ASSERT_TRUE(file.ok());
  ShapeTemplate made = file->front();
  made.name = "made-here";
  const std::string created = (dir / "made-here.h5").string();
  ASSERT_TRUE(WriteTemplateLibrary(created, {made}).ok());

  server::ServerTemplateCatalog catalog({{kLibrary, TemplateCatalog::Origin::kServerLibrary}},
                                        nullptr);
  const int before = catalog.size();
  ASSERT_TRUE(catalog.AddCreated(created).ok());
  EXPECT_EQ(catalog.size(), before + 1);
  EXPECT_EQ(catalog.Find("templates/made-here")->library(), "created");
  // The same name again: ALREADY_EXISTS, nothing added.
  EXPECT_EQ(catalog.AddCreated(created).code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(catalog.size(), before + 1);
  // A library template cannot be removed; a created one can, and its file is named.
  const std::string library_name = "templates/" + TemplateIdOf(file->front().name);
  EXPECT_EQ(catalog.RemoveCreated(library_name).status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(catalog.RemoveCreated("templates/sphere").status().code(),
            StatusCode::kFailedPrecondition);
  StatusOr<std::string> removed = catalog.RemoveCreated("templates/made-here");
  ASSERT_TRUE(removed.ok()) << removed.status().message();
  EXPECT_EQ(removed.value(), created);
  EXPECT_FALSE(catalog.Find("templates/made-here").has_value());
  EXPECT_EQ(catalog.RemoveCreated("templates/made-here").status().code(), StatusCode::kNotFound);
}

TEST(TemplateCatalog, AnUnreadableFileIsSkippedWithAReason) {
  std::vector<std::string> log;
  const TemplateCatalog catalog({{"/nonexistent/lib.h5", TemplateCatalog::Origin::kServerLibrary}},
                                &log);
  EXPECT_EQ(catalog.size(), 1);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find("/nonexistent/lib.h5: skipped"), std::string::npos) << log[0];
}

TEST(TemplateIds, AreLowerCaseWithDashesAndSafeInPaths) {
  EXPECT_EQ(TemplateIdOf("MA106A-1_fine 00003"), "ma106a-1-fine-00003");
  EXPECT_TRUE(IsValidTemplateId("ma106a-1-fine-00003"));
  EXPECT_FALSE(IsValidTemplateId(""));
  EXPECT_FALSE(IsValidTemplateId("1abc"));
  EXPECT_FALSE(IsValidTemplateId("../etc"));
  EXPECT_FALSE(IsValidTemplateId("Upper"));
  EXPECT_FALSE(IsValidTemplateId(std::string(64, 'a')));
  EXPECT_TRUE(IsValidTemplateId(std::string(63, 'a')));
}

}  // namespace
}  // namespace graindem::jobs
