#include "engine/scenes/campaign.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <future>
#include <mutex>
#include <optional>
#include <set>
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

// The approaches of a campaign's consolidations, passed on (SpecimenOptions::approach_from):
// tests are taken in the order of their stress, and each goes on from the approach of the test
// below it once that one's approach has ended, so the campaign closes the walls once.
class ApproachChain {
 public:
  explicit ApproachChain(const std::vector<double>& stresses) : ends_(stresses.size()) {
    order_.resize(stresses.size());
    for (size_t k = 0; k < order_.size(); ++k) order_[k] = k;
    std::stable_sort(order_.begin(), order_.end(),
                     [&](size_t a, size_t b) { return stresses[a] < stresses[b]; });
    for (auto& e : ends_) futures_.push_back(e.get_future().share());
    below_.assign(stresses.size(), kNone);
    for (size_t i = 1; i < order_.size(); ++i) below_[order_[i]] = order_[i - 1];
  }
  // The tests in the order they are to be taken.
  const std::vector<size_t>& order() const { return order_; }

  // Tests at once, `engine_threads` OpenMP threads each, of `all_threads`: while the first
  // test's approach runs, every other test waits for it, so that approach takes all threads
  // (the engine's results do not depend on the thread count).
  void SetThreads(int engine_threads, int all_threads) {
    engine_threads_ = engine_threads;
    all_threads_ = all_threads;
  }

  // Test k's consolidation options: from the approach below it (waiting for its end), and
  // handing on its own. Called on the thread that runs the test.
  void Wire(size_t k, SpecimenOptions& so) {
    const bool first = below_[k] == kNone;
    if (!first) so.approach_from = futures_[below_[k]].get();
    if (first && all_threads_ > engine_threads_) omp_set_num_threads(all_threads_);
    so.approach_end = [this, k, first](std::shared_ptr<const ApproachSnapshot> s) {
      Publish(k, std::move(s));
      if (first && all_threads_ > engine_threads_) omp_set_num_threads(engine_threads_);
    };
  }
  // After test k's consolidation, whatever became of it: a test above it that still waits
  // starts from its own start.
  void Finish(size_t k) {
    Publish(k, nullptr);
    if (below_[k] == kNone && all_threads_ > engine_threads_) omp_set_num_threads(engine_threads_);
  }

 private:
  static constexpr size_t kNone = static_cast<size_t>(-1);
  void Publish(size_t k, std::shared_ptr<const ApproachSnapshot> s) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (published_.insert(k).second) ends_[k].set_value(std::move(s));
  }
  std::vector<size_t> order_, below_;
  std::vector<std::promise<std::shared_ptr<const ApproachSnapshot>>> ends_;
  std::vector<std::shared_future<std::shared_ptr<const ApproachSnapshot>>> futures_;
  std::set<size_t> published_;
  std::mutex mutex_;
  int engine_threads_ = 1, all_threads_ = 1;
};

// Test k of the campaign: its specimen from the shared loose sample, then its shear test.
StatusOr<CampaignTest> RunCampaignTest(const CampaignOptions& o, const LooseSample& sample,
                                       size_t k, ApproachChain& chain,
                                       std::mutex& progress_mutex) {
  const double sn = o.normal_stresses_pa[k];
  SpecimenOptions so = CampaignSpecimenOptions(o, k);
  chain.Wire(k, so);
  StatusOr<Specimen> specimen = ConsolidateSpecimen(sample, so);
  chain.Finish(k);
  if (!specimen.ok()) return specimen.status();
  char line[256];
  if (o.progress) {
    std::snprintf(line, sizeof line,
                  "specimen %.0f kPa: e = %.4f, Z = %.2f, equilibrium %s, %lld steps (%lld of them "
                  "an approach shared), %.1f s wall",
                  sn / 1e3, specimen->state.void_ratio, specimen->state.coordination.z,
                  specimen->state.equilibrium ? "yes" : "no",
                  static_cast<long long>(specimen->run.steps),
                  static_cast<long long>(specimen->run.approach_steps_shared),
                  specimen->run.wall_seconds);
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
  ApproachChain chain(o.normal_stresses_pa);
  const std::vector<size_t>& order = chain.order();
  const size_t workers = std::min(n, static_cast<size_t>(o.concurrent_tests));
  if (workers <= 1) {
    for (size_t k : order) {
      tests[k] = RunCampaignTest(o, sample.value(), k, chain, progress_mutex);
      if (!tests[k]->ok()) return tests[k]->status();
    }
  } else {
    // Tests taken in the chain's order by `workers` threads (a test waits only for tests taken
    // before it); each thread sets its own OpenMP thread count (an ICV of the calling thread).
    const int all_threads = omp_get_max_threads();
    const int engine_threads = std::max(1, all_threads / static_cast<int>(workers));
    chain.SetThreads(engine_threads, all_threads);
    std::atomic<size_t> next{0};
    std::vector<std::thread> pool;
    for (size_t w = 0; w < workers; ++w) {
      pool.emplace_back([&] {
        omp_set_num_threads(engine_threads);
        for (size_t i = next++; i < n; i = next++) {
          tests[order[i]] = RunCampaignTest(o, sample.value(), order[i], chain, progress_mutex);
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
