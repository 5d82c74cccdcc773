#include "server/jobs/lab_job_runner.h"

#include <omp.h>

#include <chrono>
#include <cmath>

#include "engine/io/shear_result.h"
#include "engine/io/specimen_file.h"

namespace graindem::jobs {

namespace {

using Clock = std::chrono::steady_clock;

// Share of a test's wall time spent consolidating (measured on the paper's scenes: the shear
// stage is several times longer); only used to turn stage fractions into one job fraction.
constexpr double kConsolidationShare = 0.25;

// Turns stage progress into job progress, throttled by wall time, and turns the job's cancel
// and interrupt flags into the single stop flag the engine stages poll.
class ProgressRelay {
 public:
  ProgressRelay(const LabJobOptions& o, int test_count) : o_(o), test_count_(test_count) {}

  const std::atomic<bool>* stop_flag() const { return &stop_; }
  void set_test(int index) { test_index_ = index; }
  // Fraction of the job done before the current stage, and the stage's weight in the job.
  void set_stage(double base, double weight) {
    if (base == base_ && weight == weight_) return;
    base_ = base;
    weight_ = weight;
    stage_start_ = Clock::now();
  }

  LabProgressFn Callback() {
    return [this](const World& w, const LabProgress& p) { OnStage(w, p); };
  }

  Status Outcome(const Status& s) const {
    if (s.ok() || s.code() != StatusCode::kCancelled) return s;
    if (o_.interrupt != nullptr && o_.interrupt->load()) {
      return Status(StatusCode::kUnavailable, "interrupted by a server shutdown; the job runs "
                                              "again from its start after the restart");
    }
    return s;
  }

 private:
  void OnStage(const World& w, const LabProgress& p) {
    if ((o_.cancel != nullptr && o_.cancel->load()) ||
        (o_.interrupt != nullptr && o_.interrupt->load())) {
      stop_ = true;
    }
    if (!o_.progress) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_).count() < o_.progress_interval_s) return;
    last_ = now;
    LabJobProgress j;
    j.stage = p.stage;
    j.test_index = test_index_;
    j.test_count = test_count_;
    j.fraction = std::clamp(base_ + weight_ * p.fraction, 0.0, 1.0);
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    j.eta_s = j.fraction > 0.01 ? elapsed * (1.0 - j.fraction) / j.fraction : 0.0;
    const double stage_wall = std::chrono::duration<double>(now - stage_start_).count();
    if (stage_wall > 0.0) {
      j.member_steps_per_second = static_cast<double>(p.step) *
                                  static_cast<double>(w.members().size()) / stage_wall;
    }
    j.figures = p;
    o_.progress(w, j);
  }

  const LabJobOptions& o_;
  int test_count_ = 0;
  int test_index_ = 0;
  double base_ = -1.0, weight_ = 0.0;
  std::atomic<bool> stop_{false};
  Clock::time_point start_ = Clock::now(), stage_start_ = Clock::now(), last_{};
};

}  // namespace

StatusOr<LabJobSummary> RunLabJob(const LabJob& job, const LabJobOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const auto start = Clock::now();
  LabJobSummary sum;
  const int tests = job.kind == v1::JOB_KIND_CAMPAIGN
                        ? static_cast<int>(job.campaign.normal_stresses_pa.size())
                        : 0;
  ProgressRelay relay(o, tests);
  // The engine's writers write a temporary file and rename it when complete.
  Status written = Status::Ok();

  if (job.kind == v1::JOB_KIND_SPECIMEN) {
    SpecimenOptions so = job.specimen;
    so.cancel = relay.stop_flag();
    so.progress = relay.Callback();
    relay.set_stage(0.0, 1.0);
    StatusOr<Specimen> sp = MakeSpecimen(so);
    if (!sp.ok()) return relay.Outcome(sp.status());
    sum.file_name = "specimen.h5";
    sum.steps = sp->run.steps;
    sum.simulated_time_s = sp->run.approach_time_s + sp->run.servo_time_s;
    sum.bodies = static_cast<int>(sp->bodies.size());
    sum.walls = static_cast<int>(sp->walls.size());
    sum.void_ratio = sp->state.void_ratio;
    sum.time_step_rule = sp->run.time_step_rule;
    written = WriteSpecimenFile(o.output_path, sp.value());
  } else if (job.kind == v1::JOB_KIND_SHEAR_TEST) {
    Specimen specimen;
    double base = 0.0;
    if (!job.specimen_file.empty()) {
      StatusOr<Specimen> read = ReadSpecimenFile(job.specimen_file);
      if (!read.ok()) return read.status();
      specimen = std::move(read.value());
    } else {
      SpecimenOptions so = job.specimen;
      so.cancel = relay.stop_flag();
      so.progress = relay.Callback();
      relay.set_stage(0.0, kConsolidationShare);
      StatusOr<Specimen> made = MakeSpecimen(so);
      if (!made.ok()) return relay.Outcome(made.status());
      specimen = std::move(made.value());
      sum.steps += specimen.run.steps;
      sum.simulated_time_s += specimen.run.approach_time_s + specimen.run.servo_time_s;
      base = kConsolidationShare;
    }
    DirectShearOptions ds = job.shear;
    ds.cancel = relay.stop_flag();
    ds.progress = relay.Callback();
    relay.set_stage(base, 1.0 - base);
    StatusOr<ShearResult> r = RunDirectShear(specimen, ds);
    if (!r.ok()) return relay.Outcome(r.status());
    sum.file_name = "shear_test.h5";
    sum.steps += r->steps;
    if (!r->series.empty()) sum.simulated_time_s += r->series.back().time_s;
    sum.bodies = static_cast<int>(r->bodies);
    sum.walls = static_cast<int>(kShearWallCount);
    sum.void_ratio = r->initial_void_ratio;
    sum.peak_friction_angle_deg = r->peak_friction_angle_deg;
    sum.residual_friction_angle_deg = r->residual_friction_angle_deg;
    sum.time_step_rule = r->time_step_rule;
    written = WriteShearResultFile(o.output_path, r.value());
  } else if (job.kind == v1::JOB_KIND_CAMPAIGN) {
    CampaignOptions co = job.campaign;
    co.specimen.cancel = relay.stop_flag();
    co.shear.cancel = relay.stop_flag();
    // Each test consolidates, then shears: the stage callbacks place themselves in the job by
    // the test's stress (the campaign runs the stresses in the given order).
    const std::vector<double> stresses = co.normal_stresses_pa;
    auto index_of = [stresses](double sn) {
      for (size_t k = 0; k < stresses.size(); ++k) {
        if (stresses[k] == sn) return static_cast<int>(k);
      }
      return 0;
    };
    const double n = static_cast<double>(stresses.size());
    LabProgressFn forward = relay.Callback();
    co.specimen.progress = [&, forward](const World& w, const LabProgress& p) {
      const int k = index_of(p.target_stress_pa);
      relay.set_test(k + 1);
      relay.set_stage(k / n, kConsolidationShare / n);
      forward(w, p);
    };
    co.shear.progress = [&, forward](const World& w, const LabProgress& p) {
      const int k = index_of(p.target_stress_pa);
      relay.set_test(k + 1);
      relay.set_stage((k + kConsolidationShare) / n, (1.0 - kConsolidationShare) / n);
      forward(w, p);
    };
    StatusOr<CampaignResult> r = RunCampaign(co);
    if (!r.ok()) return relay.Outcome(r.status());
    sum.file_name = "campaign.h5";
    for (const CampaignTest& t : r->tests) {
      sum.steps += t.specimen_run.steps + t.shear.steps;
      sum.simulated_time_s += t.specimen_run.approach_time_s + t.specimen_run.servo_time_s;
      if (!t.shear.series.empty()) sum.simulated_time_s += t.shear.series.back().time_s;
    }
    sum.bodies = static_cast<int>(r->bodies);
    sum.walls = static_cast<int>(kShearWallCount);
    if (!r->tests.empty()) sum.void_ratio = r->tests.front().specimen.void_ratio;
    sum.peak_friction_angle_deg = r->peak_fit.friction_angle_deg;
    sum.residual_friction_angle_deg = r->residual_fit.friction_angle_deg;
    if (!r->tests.empty()) sum.time_step_rule = r->tests.back().shear.time_step_rule;
    written = WriteCampaignFile(o.output_path, r.value());
  } else {
    return InvalidArgument("spec: not a laboratory job kind");
  }
  if (!written.ok()) return written;
  sum.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return sum;
}

void ToProgressProto(const LabJobProgress& p, v1::Progress* out) {
  out->set_stage(p.stage);
  out->set_step(p.figures.step);
  out->set_simulated_time_s(p.figures.time_s);
  out->set_fraction(p.fraction);
  out->set_eta_s(p.eta_s);
  out->set_steps_per_second(p.member_steps_per_second);
  out->set_test_index(p.test_index);
  out->set_test_count(p.test_count);
  out->set_shear_ratio(p.figures.shear_ratio);
  out->set_shear_stress_pa(p.figures.shear_stress_pa);
  out->set_normal_stress_pa(p.figures.normal_stress_pa);
  out->set_void_ratio(p.figures.void_ratio);
}

}  // namespace graindem::jobs
