// The accuracy presets (engine/scenes/accuracy_presets.h): the default preset is the engine's
// default, the presets are ordered by cost, and each time-step fraction delivers the
// restitution and energy errors the preset states (measured here against a converged run).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/physics/time_step.h"
#include "engine/scenes/accuracy_presets.h"
#include "engine/shape/sampled_mass_properties.h"
#include "tests/stability/stability_scenes.h"

namespace graindem {
namespace {

using namespace stability;  // NOLINT

TEST(AccuracyPresets, DefaultIsTheEngineDefaultAndPresetsAreOrderedByCost) {
  EXPECT_EQ(FindAccuracyPreset("default")->rayleigh_fraction, kDefaultRayleighFraction);
  EXPECT_EQ(FindAccuracyPreset("fast"), &kAccuracyPresets[0]);
  EXPECT_EQ(FindAccuracyPreset("accurate"), &kAccuracyPresets[2]);
  EXPECT_EQ(FindAccuracyPreset("exact"), nullptr);
  for (size_t k = 0; k + 1 < kAccuracyPresets.size(); ++k) {
    const AccuracyPreset& cheap = kAccuracyPresets[k];
    const AccuracyPreset& dear = kAccuracyPresets[k + 1];
    EXPECT_GT(cheap.rayleigh_fraction, dear.rayleigh_fraction);
    EXPECT_GT(cheap.max_inertial_number, dear.max_inertial_number);
    EXPECT_LE(cheap.mass_sample_points_per_replica, dear.mass_sample_points_per_replica);
    EXPECT_GT(cheap.restitution_error, dear.restitution_error);
  }
  EXPECT_EQ(FindAccuracyPreset("campaign"), &kCampaignAccuracy);
  for (const AccuracyPreset& p : kNamedPresets) {
    EXPECT_LE(p.rayleigh_fraction, kMaxRayleighFraction) << p.name;
  }
}

TEST(AccuracyPresets, ShearVelocityPutsTheBoxAtTheInertialNumber) {
  // I = (v/H) d / √(σ/ρ) inverted: H = 20 mm, d = 1.5 mm, σ = 100 kPa, ρ = 2600 kg/m³.
  const double v = ShearVelocityForInertialNumber(1e-3, 20e-3, 1.5e-3, 1e5, 2600.0);
  EXPECT_NEAR((v / 20e-3) * 1.5e-3 / std::sqrt(1e5 / 2600.0), 1e-3, 1e-15);
}

// Each preset's fraction: restitution within its stated RMS error of the converged value (over
// e = 0.3 and 0.9, 0.1 / 1 / 10 m/s and 8 phases of first touch), and the e = 1 gas within its
// stated energy error.
TEST(AccuracyPresets, EachTimeStepFractionDeliversItsStatedErrors) {
  struct Case {
    double e, v, reference;
  };
  std::vector<Case> cases;
  for (double e : {0.3, 0.9}) {
    for (double speed : {0.1, 1.0, 10.0}) {
      ImpactOptions o;
      o.material = Paper(e, 0.0);
      o.normal_speed = speed;
      o.rayleigh_fraction = 0.005;
      cases.push_back({e, speed, BinaryImpact(o).restitution});
    }
  }
  for (const AccuracyPreset& p : kNamedPresets) {
    SCOPED_TRACE(std::string(p.name));
    double sq = 0.0;
    int n = 0;
    const int phases = 8;
    for (const Case& c : cases) {
      for (int k = 0; k < phases; ++k) {
        ImpactOptions o;
        o.material = Paper(c.e, 0.0);
        o.normal_speed = c.v;
        o.rayleigh_fraction = p.rayleigh_fraction;
        o.gap_phase = (k + 0.5) / phases;
        const ImpactResult r = BinaryImpact(o);
        ASSERT_TRUE(r.status.ok()) << r.status.message();
        sq += std::pow(r.restitution / c.reference - 1.0, 2);
        ++n;
      }
    }
    const double rms = std::sqrt(sq / n);
    EXPECT_LT(rms, p.restitution_error);
    // And the preset is not needlessly expensive: its error is within 2.5× of its stated bound.
    EXPECT_GT(rms, p.restitution_error / 2.5);

    BoxOptions b;
    b.per_side = 4;
    b.spacing = 2.1e-3;
    b.radius_ratio = 1.3;
    b.rayleigh_fraction = p.rayleigh_fraction;
    World gas = BoxOfSpheres(b);
    const double e0 = TotalEnergy(gas);
    double worst = 0.0;
    const int steps = static_cast<int>(3000 * 0.1 / p.rayleigh_fraction);
    for (int s = 0; s < steps; ++s) {
      ASSERT_TRUE(gas.Step().ok());
      if (s % 5 == 0) worst = std::max(worst, std::abs(TotalEnergy(gas) / e0 - 1.0));
    }
    EXPECT_LT(worst, p.energy_error);
  }
}

// Each preset's mass-sample count on an ellipsoid (semi-axes 1, 0.7, 0.5 mm, tilted): the
// replicas' own standard error of the volume is within the stated bound, and the estimate is
// within 3 standard errors of the exact 4/3 π abc.
TEST(AccuracyPresets, EachMassSampleCountDeliversItsStatedVolumeError) {
  const Vec3 semi(1e-3, 0.7e-3, 0.5e-3);
  const Mat3 rot = Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Aabb box;
  for (int a = 0; a < 3; ++a) {
    const double h = std::sqrt((rot.row(a).transpose().cwiseProduct(semi)).squaredNorm());
    box.lower[a] = -h;
    box.upper[a] = h;
  }
  const double exact = 4.0 / 3.0 * std::numbers::pi * semi.prod();
  for (const AccuracyPreset& p : kNamedPresets) {
    SCOPED_TRACE(std::string(p.name));
    const SamplingOptions o{SamplingMethod::kQuasiMonteCarlo, p.mass_sample_points_per_replica,
                            p.mass_sample_replicas, 3};
    const SampledMassProperties r = SampleMassProperties(
        box, [&](const Vec3& x) { return (rot.transpose() * x).cwiseQuotient(semi).squaredNorm() <= 1.0; },
        o);
    EXPECT_LT(r.volume_error / exact, p.volume_error);
    EXPECT_NEAR(r.estimate.volume, exact, 3.0 * r.volume_error);
  }
}

}  // namespace
}  // namespace graindem
