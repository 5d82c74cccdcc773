// Scene JSON → engine description: accepted input, and every kind of bad input rejected with a
// message that names the field and the allowed range.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "server/jobs/scene_from_proto.h"

namespace graindem::jobs {
namespace {

const std::string kExample = std::string(GRAINDEM_SOURCE_DIR) + "/docs/examples/oblique_impact.json";

TEST(SceneJson, ExampleLoadsWithSiValues) {
  std::string json;
  auto scene = LoadSceneFile(kExample, &json);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_FALSE(json.empty());
  ASSERT_EQ(scene->spheres.size(), 2u);
  EXPECT_DOUBLE_EQ(scene->spheres[1].radius, 0.0008);
  EXPECT_DOUBLE_EQ(scene->spheres[0].angular_velocity.y(), 20.0);
  EXPECT_DOUBLE_EQ(scene->materials[0].youngs_modulus_pa, 5e7);
  ASSERT_EQ(scene->walls.size(), 1u);
  EXPECT_EQ(scene->walls[0].kind, WallKind::kPlane);
  EXPECT_DOUBLE_EQ(scene->gravity.z(), -9.81);
  EXPECT_DOUBLE_EQ(scene->time_step, 1e-7);
  EXPECT_TRUE(scene->output.contacts);
}

std::string Scene(const std::string& material, const std::string& body,
                  const std::string& extra = "") {
  return R"({"materials": [)" + material + R"(], "bodies": [)" + body +
         R"(], "duration_s": 0.001)" + extra + "}";
}
const std::string kMaterial =
    R"({"name": "m", "youngs_modulus_pa": 5e7, "poisson_ratio": 0.15, "restitution": 0.5, "friction": 0.4})";
const std::string kBody = R"({"radius_m": 0.001, "density_kg_m3": 2600})";

struct BadCase {
  const char* name;
  std::string json;
  std::string must_mention;  // field name and range in the message
};

class BadScene : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScene, IsRejectedNamingTheField) {
  const BadCase& c = GetParam();
  auto proto = ParseSceneJson(c.json);
  Status s = proto.ok() ? SceneFromProto(proto.value()).status() : proto.status();
  ASSERT_FALSE(s.ok()) << c.name;
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find(c.must_mention), std::string::npos)
      << "message: " << s.message() << "\nmissing: " << c.must_mention;
}

std::string With(std::string base, const std::string& from, const std::string& to) {
  base.replace(base.find(from), from.size(), to);
  return base;
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, BadScene,
    ::testing::Values(
        BadCase{"unknown_field", Scene(kMaterial, kBody, R"(, "durration_s": 1)"), "durration_s"},
        BadCase{"negative_radius", Scene(kMaterial, With(kBody, "0.001", "-0.001")),
                "bodies[0].radius_m = -0.001 is outside the allowed range (0, inf) m"},
        BadCase{"zero_density", Scene(kMaterial, With(kBody, "2600", "0")),
                "bodies[0].density_kg_m3 = 0 is outside the allowed range (0, inf)"},
        BadCase{"poisson_high", Scene(With(kMaterial, "0.15", "0.5"), kBody),
                "materials[0].poisson_ratio = 0.5 is outside the allowed range (-1, 0.5)"},
        BadCase{"poisson_low", Scene(With(kMaterial, "0.15", "-1"), kBody),
                "materials[0].poisson_ratio = -1 is outside the allowed range (-1, 0.5)"},
        BadCase{"restitution_zero", Scene(With(kMaterial, "0.5,", "0,"), kBody),
                "materials[0].restitution = 0 is outside the allowed range (0, 1]"},
        BadCase{"restitution_high", Scene(With(kMaterial, "0.5,", "1.5,"), kBody),
                "materials[0].restitution = 1.5 is outside the allowed range (0, 1]"},
        BadCase{"missing_friction", Scene(With(kMaterial, R"(, "friction": 0.4)", ""), kBody),
                "materials[0].friction (range [0, inf)) is required"},
        BadCase{"unknown_material", Scene(kMaterial, With(kBody, "{", R"({"material": "x", )")),
                "bodies[0].material = 'x' is not a defined material name"},
        BadCase{"no_duration", With(Scene(kMaterial, kBody), R"(, "duration_s": 0.001)", ""),
                "duration_s = 0 is outside the allowed range (0, inf) s"},
        BadCase{"wall_without_shape",
                Scene(kMaterial, kBody, R"(, "walls": [{"name": "w"}])"),
                "walls[0]: one of 'plane' or 'plate' is required"},
        BadCase{"dt_too_large", Scene(kMaterial, kBody, R"(, "time_step": {"dt_s": 1e-4})"),
                "time_step.dt_s"},
        BadCase{"not_json", "{materials: ", "invalid scene JSON"}),
    [](const auto& p) { return std::string(p.param.name); });

const std::string kClumpExample =
    std::string(GRAINDEM_SOURCE_DIR) + "/docs/examples/clump_drop.json";

TEST(SceneJson, ClumpExampleLoads) {
  auto scene = LoadSceneFile(kClumpExample);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->clump_types.size(), 1u);
  EXPECT_EQ(scene->clump_types[0].member_radii.size(), 2u);
  EXPECT_DOUBLE_EQ(scene->clump_types[0].principal_inertia.x(), 2.7227e-13);
  ASSERT_EQ(scene->clumps.size(), 1u);
  EXPECT_DOUBLE_EQ(scene->clumps[0].orientation.w(), 0.9553);
  EXPECT_EQ(scene->spheres.size(), 1u);
}

// The clump example with one substitution, parsed and converted.
Status ClumpSceneWith(const std::string& from, const std::string& to) {
  std::ifstream in(kClumpExample);
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = json.find(from);
  if (at == std::string::npos) return Internal("test: '" + from + "' not in the example");
  json.replace(at, from.size(), to);
  auto proto = ParseSceneJson(json);
  return proto.ok() ? SceneFromProto(proto.value()).status() : proto.status();
}

TEST(SceneJson, BadClumpTypesAreRejectedNamingTheProblem) {
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {R"([{"offset_m": {"x": 0.0007}, "radius_m": 0.0005},
                 {"offset_m": {"x": -0.0007}, "radius_m": 0.0005}])",
       "[]", "clump_types[0].members: a clump type needs at least one member sphere"},
      {R"("x": 2.7227e-13)", R"("x": -1e-13)",
       "clump_types[0].principal_inertia_kg_m2.x = -1e-13 is outside the allowed range (0, inf)"},
      {R"("x": 2.7227e-13, "y": 1.6064e-12, "z": 1.6064e-12)",
       R"("x": 1e-13, "y": 1e-13, "z": 1.6064e-12)", "violates the triangle inequality"},
      {R"("offset_m": {"x": -0.0007})", R"("offset_m": {"x": -0.007})",
       "clump_types[0].members[1] reaches"},
      {R"("type": "dumbbell", )", R"("type": "nope", )",
       "clumps[0].type = 'nope' is not a defined clump type name"},
      {R"("mass_kg": 2.7227e-6)", R"("mass_kg": 0)", "clump_types[0].mass_kg = 0 is outside"},
      {R"("orientation": {"w": 0.9553, "y": 0.2955})", R"("orientation": {"w": 0})",
       "clumps[0].orientation must be a non-zero finite quaternion"},
  };
  for (const Case& c : cases) {
    const Status s = ClumpSceneWith(c.from, c.to);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << c.message << ": " << s.message();
    EXPECT_NE(s.message().find(c.message), std::string::npos) << s.message();
  }
}

// time_step.rule selects the contact rule for the clumps (docs/engine.md); an unknown rule is
// refused naming the field and the allowed values.
TEST(SceneJson, TheTimeStepRuleIsReadAndAnUnknownOneRefused) {
  std::ifstream in(kClumpExample);
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = R"("duration_s": 0.05)";
  ASSERT_NE(json.find(from), std::string::npos);
  auto convert = [&](const std::string& time_step) {
    std::string j = json;
    j.replace(j.find(from), from.size(), from + R"(, "time_step": )" + time_step);
    auto proto = ParseSceneJson(j);
    return proto.ok() ? SceneFromProto(proto.value()) : StatusOr<SceneDescription>(proto.status());
  };
  auto contact = convert(R"({"rule": "contact", "contact_fraction": 0.2})");
  ASSERT_TRUE(contact.ok()) << contact.status().message();
  EXPECT_EQ(contact->time_step_rule, TimeStepRule::kContact);
  EXPECT_EQ(contact->contact_fraction, 0.2);
  auto dt = ChooseTimeStep(contact.value());
  ASSERT_TRUE(dt.ok()) << dt.status().message();
  EXPECT_EQ(dt->rule, TimeStepRule::kContact);
  EXPECT_NE(dt->Describe().find("contact rule"), std::string::npos) << dt->Describe();
  auto plain = convert("{}");
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->time_step_rule, TimeStepRule::kAuto);  // the default: contact for clumps
  auto bad = convert(R"({"rule": "fast"})");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("time_step.rule = 'fast'"), std::string::npos)
      << bad.status().message();
  auto fraction = convert(R"({"rule": "contact", "contact_fraction": 0.5})");
  ASSERT_FALSE(fraction.ok());
  EXPECT_NE(fraction.status().message().find("time_step.contact_fraction = 0.5"),
            std::string::npos)
      << fraction.status().message();
}

TEST(SceneJson, MissingFileIsNotFound) {
  auto scene = LoadSceneFile("/nonexistent/scene.json");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.status().code(), StatusCode::kNotFound);
  EXPECT_NE(scene.status().message().find("/nonexistent/scene.json"), std::string::npos);
}

}  // namespace
}  // namespace graindem::jobs
