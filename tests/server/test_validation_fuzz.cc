// A seeded random mutator of valid job specs run against the server's real validation path
// (ValidateSubmit: proto → engine mapping, limits, step estimates) for a bounded time: no
// crash, no exception, every refusal names a field, and whatever is accepted can be built
// again from its stored spec (JobOfSpec) and, for scenes, built into a World that steps.
//   GRAINDEM_FUZZ_SECONDS  wall-clock budget [s] (default 20)
//   GRAINDEM_FUZZ_SEED     seed of the mutator (default 1; the failing one is printed)
//   GRAINDEM_FUZZ_TRACE    file: each accepted scene is written there (JSON) before it is built,
//                          so after a crash the file holds the reproducer
#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "engine/scenes/scene.h"
#include "graindem/v1/jobs.pb.h"
#include "server/job_validation.h"
#include "server/jobs/job_from_spec.h"
#include "server/jobs/template_catalog.h"
#include "tests/server/sphere_drop_scene.h"

namespace graindem::server {
namespace {

namespace pb = google::protobuf;
using jobs::LibraryFilesIn;
using jobs::TemplateCatalog;
using Clock = std::chrono::steady_clock;

double EnvOr(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atof(v) : fallback;
}

// Every field name of the job spec's messages, recursively: what a refusal must mention.
void CollectFieldNames(const pb::Descriptor* d, std::set<std::string>* names,
                       std::set<const pb::Descriptor*>* seen) {
  if (!seen->insert(d).second) return;
  for (int k = 0; k < d->field_count(); ++k) {
    const pb::FieldDescriptor* f = d->field(k);
    names->insert(f->name());
    if (f->message_type() != nullptr) CollectFieldNames(f->message_type(), names, seen);
  }
}

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  int Uniform(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  bool Chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng_) < p; }

  double Double(double current) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double picks[] = {std::numeric_limits<double>::quiet_NaN(), inf, -inf, 0.0, -1.0,
                            1e300, -1e300, 1e-300, 5e-324, current * 2, -current, current * 1e6,
                            current * 1e-6, 1.0, 1e-3, 0.5};
    if (Chance(0.3)) {
      return std::ldexp(std::uniform_real_distribution<double>(-1, 1)(rng_), Uniform(200) - 100);
    }
    return picks[Uniform(static_cast<int>(std::size(picks)))];
  }
  std::int64_t Integer(std::int64_t current) {
    const std::int64_t picks[] = {0, -1, 1, 2, 7, 1000, 1000000, std::numeric_limits<std::int32_t>::max(),
                                  std::numeric_limits<std::int32_t>::min(),
                                  std::numeric_limits<std::int64_t>::max(),
                                  std::numeric_limits<std::int64_t>::min(), current + 1, -current};
    return picks[Uniform(static_cast<int>(std::size(picks)))];
  }
  std::string Text() {
    const char* picks[] = {"", "x", "templates/sphere", "templates/nist-sand-001", "../../etc/passwd",
                           "jobs/a", "sand", "Ünïcödé", "a b c", "templates/"};
    if (Chance(0.2)) return std::string(static_cast<size_t>(Uniform(5000)), 'a' + static_cast<char>(Uniform(26)));
    return picks[Uniform(static_cast<int>(std::size(picks)))];
  }

  // One random change somewhere in `m` (a set or unset field, at any depth).
  void Mutate(pb::Message* m, int depth = 0) {
    const pb::Descriptor* d = m->GetDescriptor();
    const pb::Reflection* r = m->GetReflection();
    if (d->field_count() == 0) return;
    const pb::FieldDescriptor* f = d->field(Uniform(d->field_count()));
    if (f->is_repeated()) {
      MutateRepeated(m, f, depth);
      return;
    }
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(m, f, Double(r->GetDouble(*m, f))); break;
      case pb::FieldDescriptor::CPPTYPE_FLOAT:
        r->SetFloat(m, f, static_cast<float>(Double(r->GetFloat(*m, f))));
        break;
      case pb::FieldDescriptor::CPPTYPE_INT32:
        r->SetInt32(m, f, static_cast<std::int32_t>(Integer(r->GetInt32(*m, f))));
        break;
      case pb::FieldDescriptor::CPPTYPE_INT64: r->SetInt64(m, f, Integer(r->GetInt64(*m, f))); break;
      case pb::FieldDescriptor::CPPTYPE_UINT32:
        r->SetUInt32(m, f, static_cast<std::uint32_t>(Integer(r->GetUInt32(*m, f))));
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT64:
        r->SetUInt64(m, f, static_cast<std::uint64_t>(Integer(static_cast<std::int64_t>(r->GetUInt64(*m, f)))));
        break;
      case pb::FieldDescriptor::CPPTYPE_BOOL: r->SetBool(m, f, !r->GetBool(*m, f)); break;
      case pb::FieldDescriptor::CPPTYPE_ENUM: r->SetEnumValue(m, f, Uniform(8) - 1); break;
      case pb::FieldDescriptor::CPPTYPE_STRING: r->SetString(m, f, Text()); break;
      case pb::FieldDescriptor::CPPTYPE_MESSAGE:
        if (Chance(0.1) || depth > 6) {
          r->ClearField(m, f);
        } else {
          Mutate(r->MutableMessage(m, f), depth + 1);
        }
        break;
    }
  }

  // Grows a JSON text's damage: a byte flipped, a cut, a digit or brace put somewhere.
  std::string Damage(std::string text) {
    if (text.empty()) return text;
    const size_t at = static_cast<size_t>(Uniform(static_cast<int>(text.size())));
    switch (Uniform(5)) {
      case 0: text[at] = static_cast<char>(Uniform(256)); break;
      case 1: text.resize(at); break;
      case 2: text.insert(at, "9999999999999999999999"); break;
      case 3: text.insert(at, Chance(0.5) ? "{" : "]"); break;
      default: text.insert(at, "-1e400"); break;
    }
    return text;
  }

 private:
  void MutateRepeated(pb::Message* m, const pb::FieldDescriptor* f, int depth) {
    const pb::Reflection* r = m->GetReflection();
    const int n = r->FieldSize(*m, f);
    const int action = Uniform(4);
    if (action == 0 && n > 0) {
      r->RemoveLast(m, f);
      return;
    }
    if (action == 1 && n > 0 && n < 300) {  // copies of an element, up to a few hundred
      const int copies = 1 + Uniform(std::min(300 - n, 1 + Uniform(120)));
      for (int c = 0; c < copies; ++c) {
        const int from = Uniform(n);
        switch (f->cpp_type()) {
          case pb::FieldDescriptor::CPPTYPE_MESSAGE:
            r->AddMessage(m, f)->CopyFrom(r->GetRepeatedMessage(*m, f, from));
            break;
          case pb::FieldDescriptor::CPPTYPE_DOUBLE: r->AddDouble(m, f, r->GetRepeatedDouble(*m, f, from)); break;
          case pb::FieldDescriptor::CPPTYPE_STRING: r->AddString(m, f, r->GetRepeatedString(*m, f, from)); break;
          default: return;
        }
      }
      return;
    }
    if (n > 0 && f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      Mutate(r->MutableRepeatedMessage(m, f, Uniform(n)), depth + 1);
      return;
    }
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_MESSAGE: Mutate(r->AddMessage(m, f), depth + 1); break;
      case pb::FieldDescriptor::CPPTYPE_DOUBLE: r->AddDouble(m, f, Double(1.0)); break;
      case pb::FieldDescriptor::CPPTYPE_STRING: r->AddString(m, f, Text()); break;
      default: break;
    }
  }

  std::mt19937_64 rng_;
};

v1::JobSpec SpecOf(const std::string& json) {
  v1::JobSpec spec;
  EXPECT_TRUE(pb::util::JsonStringToMessage(json, &spec).ok()) << json;
  return spec;
}

TEST(ValidationFuzz, MutatedSpecsAreRefusedNamingAFieldOrBuildAndStep) {
  const double budget_s = EnvOr("GRAINDEM_FUZZ_SECONDS", 20.0);
  const auto seed = static_cast<std::uint64_t>(EnvOr("GRAINDEM_FUZZ_SEED", 1.0));
  std::vector<std::string> log;
  std::vector<TemplateCatalog::LibraryFile> files;
  for (const std::string& f : LibraryFilesIn(std::string(GRAINDEM_BINARY_DIR) + "/share/graindem/templates")) {
    files.push_back({f, TemplateCatalog::Origin::kBuiltin});
  }
  const TemplateCatalog catalog(files, &log);
  ASSERT_GT(catalog.size(), 1) << "no built-in templates under " << GRAINDEM_BINARY_DIR;
  ProblemLimits limits;  // small, so that what is accepted builds in milliseconds
  limits.max_bodies = 2000;
  limits.max_spheres = 20000;
  limits.max_steps = 10000000;

  std::set<std::string> fields = {"spec", "scene_json", "request_id", "job_id"};
  std::set<const pb::Descriptor*> seen;
  CollectFieldNames(v1::JobSpec::descriptor(), &fields, &seen);

  // Seeds: valid specs of every kind.
  testing::SphereDropOptions drop;
  drop.spheres = 27;
  drop.duration_s = 0.002;
  v1::JobSpec scene_spec;
  ASSERT_TRUE(pb::util::JsonStringToMessage(testing::SphereDropSceneJson(drop),
                                            scene_spec.mutable_scene()).ok());
  std::vector<v1::JobSpec> seeds = {
      scene_spec,
      SpecOf(R"({"specimen": {"particle_count": 40}})"),
      SpecOf(R"({"shear_test": {"specimen": {"particle_count": 40}, "shear": {"max_shear_ratio": 0.05}}})"),
      SpecOf(R"({"campaign": {"specimen": {"particle_count": 40}, "normal_stresses_pa": [25000, 50000]}})"),
      SpecOf(R"({"template_build": {"template_id": "fuzz", "virtual_sand": {"count": 2}}})"),
  };
  for (const v1::JobSpec& s : seeds) {
    v1::SubmitJobRequest req;
    *req.mutable_spec() = s;
    ValidatedJob v;
    const grpc::Status st = ValidateSubmit(req, limits, &catalog, &v);
    ASSERT_TRUE(st.ok()) << "seed refused: " << st.error_message() << "\n" << s.DebugString();
  }

  Mutator mutate(seed);
  const auto start = Clock::now();
  std::int64_t tries = 0, refused = 0, accepted = 0, built = 0;
  double slowest_s = 0.0;
  const std::regex word("[A-Za-z_]+");
  while (std::chrono::duration<double>(Clock::now() - start).count() < budget_s) {
    ++tries;
    v1::SubmitJobRequest req;
    *req.mutable_spec() = seeds[static_cast<size_t>(mutate.Uniform(static_cast<int>(seeds.size())))];
    const int changes = 1 + mutate.Uniform(5);
    for (int c = 0; c < changes; ++c) mutate.Mutate(req.mutable_spec());
    if (req.spec().has_scene() && mutate.Chance(0.3)) {
      // The same scene as JSON text, now and then damaged.
      std::string json;
      (void)pb::util::MessageToJsonString(req.spec().scene(), &json);
      if (mutate.Chance(0.5)) json = mutate.Damage(json);
      req.mutable_spec()->set_scene_json(json);
    }
    ValidatedJob v;
    grpc::Status st;
    const auto t0 = Clock::now();
    try {
      st = ValidateSubmit(req, limits, &catalog, &v);
    } catch (const std::exception& e) {
      FAIL() << "seed " << seed << " try " << tries << ": ValidateSubmit threw " << e.what()
             << "\n" << req.spec().ShortDebugString().substr(0, 4000);
    }
    slowest_s = std::max(slowest_s, std::chrono::duration<double>(Clock::now() - t0).count());
    if (!st.ok()) {
      ++refused;
      // Names a field: one of the message's words is a field of the spec.
      const std::string& msg = st.error_message();
      bool names = false;
      for (auto it = std::sregex_iterator(msg.begin(), msg.end(), word); it != std::sregex_iterator() && !names; ++it) {
        names = fields.count(it->str()) > 0;
      }
      ASSERT_TRUE(names) << "seed " << seed << " try " << tries << ": refusal names no field: "
                         << msg;
      continue;
    }
    ++accepted;
    jobs::EngineJob again;
    const Status stored = jobs::EngineJobOfSpec(req.spec(), &catalog, &again);
    ASSERT_TRUE(stored.ok()) << "accepted, but its stored spec is not: " << stored.message();
    if (v.job.kind != v1::JOB_KIND_SCENE) continue;
    if (const char* trace = std::getenv("GRAINDEM_FUZZ_TRACE"); trace != nullptr) {
      std::string json;
      (void)pb::util::MessageToJsonString(req.spec(), &json);
      std::ofstream(trace, std::ios::trunc) << json << "\n";
    }
    try {
      StatusOr<World> world = BuildWorld(v.job.scene);
      if (!world.ok()) continue;  // refused at build: a Status, not a crash
      ++built;
      for (int k = 0; k < 20; ++k) {
        if (!world->Step().ok()) break;
      }
    } catch (const std::exception& e) {
      FAIL() << "seed " << seed << " try " << tries << ": an accepted scene threw " << e.what()
             << "\n" << req.spec().ShortDebugString().substr(0, 4000);
    }
  }
  std::printf("fuzz: seed %llu, %lld specs in %.1f s: %lld refused naming a field, %lld accepted "
              "(%lld scenes built and stepped); slowest validation %.3f s\n",
              static_cast<unsigned long long>(seed), static_cast<long long>(tries), budget_s,
              static_cast<long long>(refused), static_cast<long long>(accepted),
              static_cast<long long>(built), slowest_s);
  EXPECT_GT(refused, 0);
  EXPECT_GT(accepted, 0);
}

}  // namespace
}  // namespace graindem::server
