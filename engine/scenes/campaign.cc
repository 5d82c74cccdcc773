#include "engine/scenes/campaign.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <thread>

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
  if (o.concurrent_tests < 1 || o.concurrent_tests > 64) {
    return InvalidArgument("campaign.concurrent_tests is " + std::to_string(o.concurrent_tests) +
                           ", outside the allowed range [1, 64]");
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

namespace {

// Test k of the campaign: its specimen from the shared loose sample, then its shear test.
StatusOr<CampaignTest> RunCampaignTest(const CampaignOptions& o, const LooseSample& sample,
                                       size_t k, std::mutex& progress_mutex) {
  const double sn = o.normal_stresses_pa[k];
  StatusOr<Specimen> specimen = ConsolidateSpecimen(sample, CampaignSpecimenOptions(o, k));
  if (!specimen.ok()) return specimen.status();
  char line[256];
  if (o.progress) {
    std::snprintf(line, sizeof line,
                  "specimen %.0f kPa: e = %.4f, Z = %.2f, equilibrium %s, %.1f s wall", sn / 1e3,
                  specimen->state.void_ratio, specimen->state.coordination.z,
                  specimen->state.equilibrium ? "yes" : "no", specimen->run.wall_seconds);
    std::lock_guard<std::mutex> lock(progress_mutex);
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
    std::lock_guard<std::mutex> lock(progress_mutex);
    o.progress(line);
  }
  return MakeCampaignTest(sn, specimen.value(), std::move(shear.value()));
}

}  // namespace

StatusOr<CampaignResult> RunCampaign(const CampaignOptions& o) {
  if (Status s = ValidateCampaignOptions(o); !s.ok()) return s;
  const auto start = std::chrono::steady_clock::now();
  // One loose sample for every test: the specimens differ only in their consolidation stress.
  StatusOr<LooseSample> sample = InsertLooseSample(o.specimen);
  if (!sample.ok()) return sample.status();
  const size_t n = o.normal_stresses_pa.size();
  std::vector<std::optional<StatusOr<CampaignTest>>> tests(n);
  std::mutex progress_mutex;
  const size_t workers = std::min(n, static_cast<size_t>(o.concurrent_tests));
  if (workers <= 1) {
    for (size_t k = 0; k < n; ++k) {
      tests[k] = RunCampaignTest(o, sample.value(), k, progress_mutex);
      if (!tests[k]->ok()) return tests[k]->status();
    }
  } else {
    // Tests taken in order by `workers` threads; each sets its own OpenMP thread count (an
    // ICV of the calling thread).
    const int engine_threads = std::max(1, omp_get_max_threads() / static_cast<int>(workers));
    std::atomic<size_t> next{0};
    std::vector<std::thread> pool;
    for (size_t w = 0; w < workers; ++w) {
      pool.emplace_back([&] {
        omp_set_num_threads(engine_threads);
        for (size_t k = next++; k < n; k = next++) {
          tests[k] = RunCampaignTest(o, sample.value(), k, progress_mutex);
        }
      });
    }
    for (std::thread& t : pool) t.join();
    for (auto& t : tests) {
      if (!t->ok()) return t->status();
    }
  }
  CampaignResult result;
  result.bodies = sample->bodies.size();
  for (auto& t : tests) result.tests.push_back(std::move(t->value()));
  if (Status s = FitCampaign(o, &result); !s.ok()) return s;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace graindem
