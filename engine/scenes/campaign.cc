#include "engine/scenes/campaign.h"

#include <chrono>
#include <cstdio>

namespace graindem {

Status ValidateCampaignOptions(const CampaignOptions& o) {
  if (o.normal_stresses_pa.size() < 2) {
    return InvalidArgument("campaign.normal_stresses_pa: needs at least 2 stresses (got " +
                           std::to_string(o.normal_stresses_pa.size()) + ")");
  }
  for (size_t k = 0; k < o.normal_stresses_pa.size(); ++k) {
    if (!(o.normal_stresses_pa[k] > 0.0)) {
      return InvalidArgument("campaign.normal_stresses_pa[" + std::to_string(k) +
                             "] is outside the allowed range (0, inf) Pa");
    }
  }
  return Status::Ok();
}

SpecimenOptions CampaignSpecimenOptions(const CampaignOptions& o, size_t test) {
  SpecimenOptions so = o.specimen;
  so.consolidation.target_stress_pa = o.normal_stresses_pa[test];
  return so;
}

DirectShearOptions CampaignShearOptions(const CampaignOptions& o, size_t test) {
  DirectShearOptions ds = o.shear;
  ds.normal_stress_pa = o.normal_stresses_pa[test];
  return ds;
}

CampaignTest MakeCampaignTest(double normal_stress_pa, const Specimen& specimen,
                              ShearResult shear) {
  CampaignTest t;
  t.normal_stress_pa = normal_stress_pa;
  t.specimen = specimen.state;
  t.specimen_run = specimen.run;
  t.shear = std::move(shear);
  return t;
}

Status FitCampaign(const CampaignOptions& o, CampaignResult* result) {
  std::vector<double> sigma, peak, residual;
  for (const CampaignTest& t : result->tests) {
    sigma.push_back(t.normal_stress_pa);
    peak.push_back(t.shear.peak_shear_stress_pa);
    residual.push_back(t.shear.residual_shear_stress_pa);
  }
  StatusOr<MohrCoulombFit> pf = FitMohrCoulomb(sigma, peak, o.intercept);
  if (!pf.ok()) return pf.status();
  StatusOr<MohrCoulombFit> rf = FitMohrCoulomb(sigma, residual, o.intercept);
  if (!rf.ok()) return rf.status();
  result->peak_fit = pf.value();
  result->residual_fit = rf.value();
  return Status::Ok();
}

StatusOr<CampaignResult> RunCampaign(const CampaignOptions& o) {
  if (Status s = ValidateCampaignOptions(o); !s.ok()) return s;
  const auto start = std::chrono::steady_clock::now();
  // One loose sample for every test: the specimens differ only in their consolidation stress.
  StatusOr<LooseSample> sample = InsertLooseSample(o.specimen);
  if (!sample.ok()) return sample.status();
  CampaignResult result;
  result.bodies = sample->bodies.size();
  for (size_t k = 0; k < o.normal_stresses_pa.size(); ++k) {
    const double sn = o.normal_stresses_pa[k];
    StatusOr<Specimen> specimen =
        ConsolidateSpecimen(sample.value(), CampaignSpecimenOptions(o, k));
    if (!specimen.ok()) return specimen.status();
    char line[256];
    if (o.progress) {
      std::snprintf(line, sizeof line,
                    "specimen %.0f kPa: e = %.4f, Z = %.2f, equilibrium %s, %.1f s wall", sn / 1e3,
                    specimen->state.void_ratio, specimen->state.coordination.z,
                    specimen->state.equilibrium ? "yes" : "no", specimen->run.wall_seconds);
      o.progress(line);
    }
    StatusOr<ShearResult> shear = RunDirectShear(specimen.value(), CampaignShearOptions(o, k));
    if (!shear.ok()) return shear.status();
    if (o.progress) {
      std::snprintf(line, sizeof line,
                    "shear %.0f kPa: peak %.2f kPa at %.1f%%, residual %.2f kPa, max dilation "
                    "%.2f%%, sigma_n rms deviation %.2f%%, %.1f s wall",
                    sn / 1e3, shear->peak_shear_stress_pa / 1e3, 100.0 * shear->peak_shear_ratio,
                    shear->residual_shear_stress_pa / 1e3, 100.0 * shear->max_dilation,
                    100.0 * shear->normal_stress_rms_deviation, shear->wall_seconds);
      o.progress(line);
    }
    result.tests.push_back(MakeCampaignTest(sn, specimen.value(), std::move(shear.value())));
  }
  if (Status s = FitCampaign(o, &result); !s.ok()) return s;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace graindem
