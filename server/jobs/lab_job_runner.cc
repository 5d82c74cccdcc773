#include "server/jobs/lab_job_runner.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "engine/io/durable_file.h"
#include "engine/io/shear_result.h"
#include "engine/io/specimen_file.h"
#include "engine/scenes/accuracy_presets.h"
#include "server/jobs/checkpoint_file.h"
#include "server/jobs/lab_checkpoint_file.h"

namespace graindem::jobs {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Wall time of a shear step over a consolidation step of the same specimen, for the ETA of a
// shear stage before its own rate is measured: friction (tangential history), twelve walls and
// the recorder make a shear step dearer. Measured 2.5 on the paper's specimen (3,600 spheres,
// 50 kPa: 615 against 242 steps/s, one engine thread).
constexpr double kShearStepCost = 2.5;

// Turns stage progress into job progress, throttled by wall time, and turns the job's cancel
// and interrupt flags into the single stop flag the engine stages poll.
//
// The job is planned in time steps, so that its fraction and ETA are measured rather than
// guessed: the current stage reports its own step estimate (exact for shear; consolidation's
// from the gap left to the expected height), the stages after it are planned from the job's
// options and what consolidation showed (height, mean diameter, time step), and the steps left
// are divided by the rate measured for each stage kind (time steps per wall second).
class ProgressRelay {
 public:
  ProgressRelay(const LabJob& job, const LabJobOptions& o) : job_(job), o_(o) {
    if (job.kind == v1::JOB_KIND_CAMPAIGN) {
      test_count_ = static_cast<int>(job.campaign.normal_stresses_pa.size());
    }
  }

  const std::atomic<bool>* stop_flag() const { return &stop_; }
  void set_test(int index) { test_index_ = index; }  // campaign: 1-based
  // Steps of stages this attempt takes from checkpoints instead of running them (a kept
  // specimen, a campaign's finished tests): done, for the job's fraction.
  void AddDoneSteps(std::int64_t steps, std::int64_t consolidation_steps) {
    done_steps_ += steps;
    if (measured_consolidation_steps_ == 0) measured_consolidation_steps_ = consolidation_steps;
  }

  LabProgressFn Callback() {
    return [this](const World& w, const LabProgress& p) { OnStage(w, p); };
  }

  Status Outcome(const Status& s) const {
    if (s.ok() || s.code() != StatusCode::kCancelled) return s;
    if (o_.interrupt != nullptr && o_.interrupt->load()) {
      return Status(StatusCode::kUnavailable,
                    o_.work_dir.empty()
                        ? "interrupted by a server shutdown; the job runs again from its start "
                          "after the restart"
                        : "interrupted by a server shutdown; the job resumes from its last "
                          "checkpoint after the restart");
    }
    return s;
  }

 private:
  // Time steps per wall second over the last 5–10 s of a stage (the cost of a step changes as
  // the packing densifies, so the recent rate predicts the next steps best).
  struct Rate {
    Clock::time_point t0{}, t1{};
    std::int64_t s0 = 0, s1 = 0;
    double value = 0.0;
    void Start(Clock::time_point now, std::int64_t step) {
      t0 = t1 = now;
      s0 = s1 = step;
    }
    void Sample(Clock::time_point now, std::int64_t step) {
      if (Seconds(now - t1) >= 5.0) {
        t0 = t1;
        s0 = s1;
        t1 = now;
        s1 = step;
      }
      const double wall = Seconds(now - t0);
      if (wall > 0.5 && step > s0) value = static_cast<double>(step - s0) / wall;
    }
    double per_second() const { return value; }
  };

  bool Consolidation(const LabProgress& p) const {
    return std::string_view(p.stage) == "consolidation";
  }

  // Steps of the shear stage of test k (0-based; a shear test: 0), planned as RunDirectShear
  // will run it: the velocity as given or from the inertial number at the expected height.
  std::int64_t PlannedShearSteps(int k) const {
    const bool campaign = job_.kind == v1::JOB_KIND_CAMPAIGN;
    const DirectShearOptions& ds = campaign ? job_.campaign.shear : job_.shear;
    const SpecimenOptions& so = campaign ? job_.campaign.specimen : job_.specimen;
    if (!(height_m_ > 0.0) || !(consolidation_dt_ > 0.0) || !(so.rayleigh_fraction > 0.0)) return 0;
    const double sigma_n = campaign ? job_.campaign.normal_stresses_pa[static_cast<size_t>(k)]
                           : ds.normal_stress_pa > 0.0 ? ds.normal_stress_pa
                                                       : so.consolidation.target_stress_pa;
    const double dt = consolidation_dt_ * ds.rayleigh_fraction / so.rayleigh_fraction;
    const double v = ds.max_inertial_number > 0.0 ? ShearVelocityForInertialNumber(
                                                        ds.max_inertial_number, height_m_,
                                                        mean_diameter_m_, sigma_n, so.density_kg_m3)
                                                  : ds.shear_velocity_m_s;
    if (!(v > 0.0) || !(dt > 0.0)) return 0;
    return ShearStageSteps(ds.max_shear_ratio, so.box_x_m, v, dt);
  }

  void OnStage(const World& w, const LabProgress& p) {
    if ((o_.cancel != nullptr && o_.cancel->load()) ||
        (o_.interrupt != nullptr && o_.interrupt->load())) {
      stop_ = true;
    }
    const auto now = Clock::now();
    const std::string key = std::to_string(test_index_) + p.stage;
    if (key != stage_key_) {  // a new stage: the previous one ended at its last step seen
      if (!stage_key_.empty()) {
        done_steps_ += last_step_;
        if (last_was_consolidation_ && measured_consolidation_steps_ == 0) {
          measured_consolidation_steps_ = last_step_;
        }
      }
      stage_key_ = key;
      stage_first_step_ = p.step;
      stage_first_time_ = now;
      (Consolidation(p) ? consolidation_rate_ : shear_rate_).Start(now, p.step);
    }
    last_step_ = p.step;
    last_was_consolidation_ = Consolidation(p);
    // The length of an approach run from its start (the first "servo" seen of a consolidation
    // that began at step 0): a later campaign test takes it over (approach_from) rather than
    // running it.
    if (last_was_consolidation_ && approach_steps_ == 0 && stage_first_step_ == 0 &&
        std::string_view(p.phase) == "servo") {
      approach_steps_ = p.step;
    }
    if (last_was_consolidation_) {
      consolidation_dt_ = p.time_step_s;
      mean_diameter_m_ = p.mean_diameter_m;
      height_m_ =
          std::string_view(p.phase) == "servo" ? p.height_m : std::max(p.expected_height_m, 0.0);
    }
    // This stage's rate, kept per stage kind for planning the later stages of that kind.
    Rate& kind_rate = last_was_consolidation_ ? consolidation_rate_ : shear_rate_;
    kind_rate.Sample(now, p.step);
    const double stage_wall = Seconds(now - stage_first_time_);
    if (!o_.progress) return;
    if (Seconds(now - last_) < o_.progress_interval_s) return;
    last_ = now;

    // Steps left, by stage kind: the current stage's, then every later stage's.
    const std::int64_t here = std::max<std::int64_t>(p.stage_steps_estimate - p.step, 0);
    std::int64_t consolidation_left = last_was_consolidation_ ? here : 0;
    std::int64_t shear_left = last_was_consolidation_ ? 0 : here;
    const int k = job_.kind == v1::JOB_KIND_CAMPAIGN ? std::max(test_index_ - 1, 0) : 0;
    const bool inline_specimen = job_.kind == v1::JOB_KIND_SHEAR_TEST && job_.specimen_file.empty();
    if ((inline_specimen || job_.kind == v1::JOB_KIND_CAMPAIGN) && last_was_consolidation_) {
      shear_left += PlannedShearSteps(k);
    }
    // Of consolidation_left, the steps later campaign tests take over from an approach before
    // them (they start at about approach_steps_): counted as the job's steps, not run.
    std::int64_t taken_over = 0;
    if (job_.kind == v1::JOB_KIND_CAMPAIGN) {
      const std::int64_t consolidation =
          measured_consolidation_steps_ > 0
              ? measured_consolidation_steps_
              : (last_was_consolidation_ ? p.stage_steps_estimate : 0);
      for (int j = k + 1; j < test_count_; ++j) {
        consolidation_left += consolidation;
        taken_over += std::min(approach_steps_, consolidation);
        shear_left += PlannedShearSteps(j);
      }
    }
    // Each stage kind's latest measured rate. Until one is measured: the job's rate so far for
    // consolidation, and the consolidation's over the shear step's cost for shear (a shear test
    // of a stored specimen: the job's rate).
    const double job_wall = Seconds(now - job_start_);
    const double job_rate =
        job_wall > 0.2 ? static_cast<double>(done_steps_ + p.step) / job_wall : 0.0;
    double c_rate = consolidation_rate_.per_second();
    if (!(c_rate > 0.0) && last_was_consolidation_) c_rate = job_rate;
    double s_rate = shear_rate_.per_second();
    if (!(s_rate > 0.0)) s_rate = c_rate > 0.0 ? c_rate / kShearStepCost : job_rate;
    const double current = last_was_consolidation_ ? c_rate : s_rate;

    LabJobProgress j;
    j.stage = p.stage;
    j.test_index = test_index_;
    j.test_count = test_count_;
    j.job_step = done_steps_ + p.step;
    j.job_total_steps = j.job_step + consolidation_left + shear_left;
    j.fraction =
        j.job_total_steps > 0
            ? std::clamp(static_cast<double>(j.job_step) / static_cast<double>(j.job_total_steps),
                         0.0, 1.0)
            : 0.0;
    j.time_steps_per_second = current;
    const bool known =
        (consolidation_left == 0 || c_rate > 0.0) && (shear_left == 0 || s_rate > 0.0);
    if (known && consolidation_left + shear_left > 0) {
      const std::int64_t run = consolidation_left - taken_over;
      j.eta_s = (run > 0 ? static_cast<double>(run) / c_rate : 0.0) +
                (shear_left > 0 ? static_cast<double>(shear_left) / s_rate : 0.0);
    }
    if (stage_wall > 0.0) {
      j.member_steps_per_second = static_cast<double>(p.step - stage_first_step_) *
                                  static_cast<double>(w.members().size()) / stage_wall;
    }
    j.figures = p;
    o_.progress(w, j);
  }

  const LabJob& job_;
  const LabJobOptions& o_;
  int test_count_ = 0;
  int test_index_ = 0;
  std::atomic<bool> stop_{false};
  std::string stage_key_;
  std::int64_t done_steps_ = 0, last_step_ = 0, stage_first_step_ = 0;
  std::int64_t measured_consolidation_steps_ = 0;
  std::int64_t approach_steps_ = 0;
  bool last_was_consolidation_ = false;
  double consolidation_dt_ = 0.0, mean_diameter_m_ = 0.0, height_m_ = 0.0;
  Rate consolidation_rate_, shear_rate_;
  Clock::time_point job_start_ = Clock::now(), stage_first_time_ = Clock::now(), last_{};
};

// A job's checkpoints within its stages: answers the engine's "due?" (the checkpoint interval
// on the wall clock, or once at a drain), writes the stage state durably to the work folder,
// and hands a stage the state it saved before, if it is of that stage and test.
class StageCheckpointer {
 public:
  StageCheckpointer(const LabJobOptions& o, bool enabled) : o_(o), enabled_(enabled) {}

  // Reads the work folder's stage checkpoint (if any). One that cannot be read (another
  // build's format, a damaged disk) or names another job (only a damaged folder has one: the
  // folder is claimed by this job) is removed, and why is kept in *refused; the stage then
  // runs from its start, with the same result.
  Status Load(std::string* refused) {
    if (!enabled_) return Status::Ok();
    StatusOr<LabStageCheckpoint> c = ReadLabStageCheckpoint(Path());
    if (c.status().code() == StatusCode::kNotFound) return Status::Ok();
    if (c.ok() && c->job_id == o_.job_id && c->spec_digest == o_.spec_digest) {
      saved_ = std::move(c.value());
      has_saved_ = true;
      return Status::Ok();
    }
    if (!c.ok() && c.status().code() != StatusCode::kDataLoss) return c.status();
    *refused = !c.ok() ? "the stage checkpoint cannot be read (" + c.status().message() + ")"
                       : "the stage checkpoint is of '" + c->job_id + "', not of '" + o_.job_id +
                             "' with this spec";
    std::error_code ec;
    std::filesystem::remove(Path(), ec);
    if (ec) return Internal("stage checkpoint '" + Path() + "': " + ec.message());
    return Status::Ok();
  }

  StageCheckpoints<ConsolidationStageState> Consolidation(int test, LabJobSummary* sum) {
    StageCheckpoints<ConsolidationStageState> c;
    if (!enabled_) return c;
    if (Matches(LabStage::kConsolidation, test)) {
      c.resume = saved_.consolidation;
      Resumed(sum, "consolidation", test, c.resume->world.step);
    }
    c.due = [this] { return Due(); };
    c.save = [this, test](const ConsolidationStageState& s) {
      LabStageCheckpoint k = Header(LabStage::kConsolidation, test);
      k.consolidation = std::shared_ptr<const ConsolidationStageState>(
          std::shared_ptr<const ConsolidationStageState>(), &s);  // not owned
      return Save(k, s.world.step);
    };
    return c;
  }

  StageCheckpoints<ShearStageState> Shear(int test, LabJobSummary* sum) {
    StageCheckpoints<ShearStageState> c;
    if (!enabled_) return c;
    if (Matches(LabStage::kShear, test)) {
      c.resume = saved_.shear;
      Resumed(sum, "shear", test, c.resume->world.step);
    }
    c.due = [this] { return Due(); };
    c.save = [this, test](const ShearStageState& s) {
      LabStageCheckpoint k = Header(LabStage::kShear, test);
      k.shear = std::shared_ptr<const ShearStageState>(std::shared_ptr<const ShearStageState>(), &s);
      return Save(k, s.world.step);
    };
    return c;
  }

  bool enabled() const { return enabled_; }

 private:
  std::string Path() const { return o_.work_dir + "/stage.bin"; }
  bool Interrupted() const { return o_.interrupt != nullptr && o_.interrupt->load(); }

  bool Matches(LabStage stage, int test) const {
    return has_saved_ && saved_.stage == stage && saved_.test == test &&
           (stage == LabStage::kConsolidation ? saved_.consolidation != nullptr
                                              : saved_.shear != nullptr);
  }

  void Resumed(LabJobSummary* sum, const char* stage, int test, std::int64_t step) {
    sum->resumed_stage = stage;
    sum->resumed_test = test;
    sum->resumed_from_step = step;
    has_saved_ = false;  // taken once
  }

  bool Due() const {
    if (Interrupted()) return !saved_at_interrupt_;
    return o_.checkpoint_interval_s > 0.0 &&
           Seconds(Clock::now() - last_) >= o_.checkpoint_interval_s;
  }

  LabStageCheckpoint Header(LabStage stage, int test) const {
    LabStageCheckpoint k;
    k.job_id = o_.job_id;
    k.spec_digest = o_.spec_digest;
    k.test = test;
    k.stage = stage;
    return k;
  }

  Status Save(const LabStageCheckpoint& k, std::int64_t step) {
    if (Status s = WriteLabStageCheckpoint(Path(), k); !s.ok()) return s;
    last_ = Clock::now();
    if (Interrupted()) saved_at_interrupt_ = true;
    if (o_.checkpointed) o_.checkpointed(step);
    return Status::Ok();
  }

  const LabJobOptions& o_;
  bool enabled_;
  LabStageCheckpoint saved_;
  bool has_saved_ = false;
  bool saved_at_interrupt_ = false;
  Clock::time_point last_ = Clock::now();
};

// The checkpoint between a specimen's consolidation and what follows: the consolidated
// specimen in `file` and then the mark `file + ".done"` that it is whole. With `resumable` (a
// work folder this job had before) and the mark there, the specimen is read back; otherwise
// made by `make` and (with `keep`: a work folder) kept. A kept specimen that cannot be read
// back is made again (why: in *refused).
StatusOr<Specimen> SpecimenStage(const std::string& file, bool keep, bool resumable,
                                 bool* from_checkpoint, std::string* refused,
                                 const std::function<StatusOr<Specimen>()>& make) {
  const std::string done = file + ".done";
  std::error_code ec;
  *from_checkpoint = false;
  if (keep && resumable && std::filesystem::exists(done, ec)) {
    StatusOr<Specimen> read = ReadSpecimenFile(file);  // as it was written then, bit for bit
    if (read.ok()) {
      *from_checkpoint = true;
      return read;
    }
    *refused = "the kept specimen cannot be read (" + read.status().message() + ")";
    std::filesystem::remove(done, ec);
  }
  StatusOr<Specimen> made = make();
  if (!made.ok() || !keep) return made;
  if (Status s = WriteSpecimenFile(file, made.value()); !s.ok()) return s;
  if (Status s = WriteFileAtomically(done, "specimen\n"); !s.ok()) return s;
  return made;
}

std::string CampaignTestPath(const std::string& work_dir, size_t test) {
  char name[32];
  std::snprintf(name, sizeof name, "/test-%02zu.bin", test);
  return work_dir + name;
}

std::string CampaignSpecimenPath(const std::string& work_dir, size_t test) {
  char name[32];
  std::snprintf(name, sizeof name, "/specimen-%02zu.h5", test);
  return work_dir + name;
}

}  // namespace

StatusOr<LabJobSummary> RunLabJob(const LabJob& job, const LabJobOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const auto start = Clock::now();
  LabJobSummary sum;
  ProgressRelay relay(job, o);
  // Every kind keeps its checkpoints in the work folder, claimed for this job and spec.
  bool resumable = false;
  if (Status s = ClaimWorkDir(o.work_dir, o.job_id, o.spec_digest, &resumable); !s.ok()) return s;
  const bool keep = !o.work_dir.empty();
  StageCheckpointer checkpoints(o, keep);
  if (resumable) {
    if (Status s = checkpoints.Load(&sum.refused_checkpoint); !s.ok()) return s;
  }
  // The engine's writers write a temporary file and rename it when complete.
  Status written = Status::Ok();

  if (job.kind == v1::JOB_KIND_SPECIMEN) {
    SpecimenOptions so = job.specimen;
    so.cancel = relay.stop_flag();
    so.progress = relay.Callback();
    so.checkpoints = checkpoints.Consolidation(0, &sum);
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
    if (!job.specimen_file.empty()) {
      StatusOr<Specimen> read = ReadSpecimenFile(job.specimen_file);
      if (!read.ok()) return read.status();
      specimen = std::move(read.value());
    } else {
      StatusOr<Specimen> made = SpecimenStage(
          o.work_dir + "/specimen.h5", keep, resumable, &sum.resumed_after_specimen,
          &sum.refused_checkpoint, [&]() -> StatusOr<Specimen> {
            SpecimenOptions so = job.specimen;
            so.cancel = relay.stop_flag();
            so.progress = relay.Callback();
            so.checkpoints = checkpoints.Consolidation(0, &sum);
            return MakeSpecimen(so);
          });
      if (!made.ok()) return relay.Outcome(made.status());
      specimen = std::move(made.value());
      if (sum.resumed_after_specimen) relay.AddDoneSteps(specimen.run.steps, specimen.run.steps);
      sum.steps += specimen.run.steps;
      sum.simulated_time_s += specimen.run.approach_time_s + specimen.run.servo_time_s;
    }
    DirectShearOptions ds = job.shear;
    ds.cancel = relay.stop_flag();
    ds.progress = relay.Callback();
    ds.checkpoints = checkpoints.Shear(0, &sum);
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
    // RunCampaign's steps (engine/scenes/campaign.h), with a checkpoint after each test and
    // between and within each test's stages.
    const CampaignOptions& co = job.campaign;
    if (Status s = ValidateCampaignOptions(co); !s.ok()) return s;
    StatusOr<LooseSample> sample = InsertLooseSample(co.specimen);  // one for every test
    if (!sample.ok()) return sample.status();
    CampaignResult result;
    result.bodies = sample->bodies.size();
    // The approaches of this attempt's consolidations: a test goes on from the one that ended
    // at the highest stress below its own (RunCampaign's chain; in memory only, so a test that
    // starts after a restart closes its walls from the start, to the same specimen).
    std::vector<std::shared_ptr<const ApproachSnapshot>> approaches;
    for (size_t k = 0; k < co.normal_stresses_pa.size(); ++k) {
      relay.set_test(static_cast<int>(k) + 1);
      const double sn = co.normal_stresses_pa[k];
      DirectShearOptions ds = CampaignShearOptions(co, k);
      if (keep && resumable) {
        StatusOr<CampaignTest> done =
            ReadCampaignTestFile(CampaignTestPath(o.work_dir, k), o.job_id, o.spec_digest, ds);
        if (done.ok()) {
          relay.AddDoneSteps(done->specimen_run.steps + done->shear.steps, done->specimen_run.steps);
          result.tests.push_back(std::move(done.value()));
          ++sum.resumed_tests;
          continue;
        }
        if (done.status().code() == StatusCode::kDataLoss) {
          // Unreadable (another build's format, a damaged disk): the test runs again.
          sum.refused_checkpoint = done.status().message();
        } else if (done.status().code() != StatusCode::kNotFound) {
          return done.status();
        }
      }
      bool specimen_kept = false;
      StatusOr<Specimen> specimen = SpecimenStage(
          CampaignSpecimenPath(o.work_dir, k), keep, resumable, &specimen_kept,
          &sum.refused_checkpoint,
          [&]() -> StatusOr<Specimen> {
            SpecimenOptions so = CampaignSpecimenOptions(co, k);
            so.cancel = relay.stop_flag();
            so.progress = relay.Callback();
            so.checkpoints = checkpoints.Consolidation(static_cast<int>(k), &sum);
            for (const auto& a : approaches) {
              const bool higher = !so.approach_from || a->stress_pa > so.approach_from->stress_pa;
              if (a->stress_pa < sn && higher) so.approach_from = a;
            }
            so.approach_end = [&approaches](std::shared_ptr<const ApproachSnapshot> a) {
              approaches.push_back(std::move(a));
            };
            return ConsolidateSpecimen(sample.value(), so);
          });
      if (!specimen.ok()) return relay.Outcome(specimen.status());
      sum.approach_steps_shared += specimen->run.approach_steps_shared;
      if (specimen_kept) {
        sum.resumed_after_specimen = true;
        relay.AddDoneSteps(specimen->run.steps, specimen->run.steps);
      }
      ds.cancel = relay.stop_flag();
      ds.progress = relay.Callback();
      ds.checkpoints = checkpoints.Shear(static_cast<int>(k), &sum);
      StatusOr<ShearResult> shear = RunDirectShear(specimen.value(), ds);
      if (!shear.ok()) return relay.Outcome(shear.status());
      result.tests.push_back(MakeCampaignTest(sn, specimen.value(), std::move(shear.value())));
      if (keep) {
        if (Status s = WriteCampaignTestFile(CampaignTestPath(o.work_dir, k), o.job_id,
                                             o.spec_digest, result.tests.back());
            !s.ok()) {
          return s;
        }
      }
    }
    if (Status s = FitCampaign(co, &result); !s.ok()) return s;
    result.wall_seconds = Seconds(Clock::now() - start);
    sum.file_name = "campaign.h5";
    for (const CampaignTest& t : result.tests) {
      sum.steps += t.specimen_run.steps + t.shear.steps;
      sum.simulated_time_s += t.specimen_run.approach_time_s + t.specimen_run.servo_time_s;
      if (!t.shear.series.empty()) sum.simulated_time_s += t.shear.series.back().time_s;
    }
    sum.bodies = static_cast<int>(result.bodies);
    sum.walls = static_cast<int>(kShearWallCount);
    if (!result.tests.empty()) sum.void_ratio = result.tests.front().specimen.void_ratio;
    sum.peak_friction_angle_deg = result.peak_fit.friction_angle_deg;
    sum.residual_friction_angle_deg = result.residual_fit.friction_angle_deg;
    if (!result.tests.empty()) sum.time_step_rule = result.tests.back().shear.time_step_rule;
    written = WriteCampaignFile(o.output_path, result);
  } else {
    return InvalidArgument("spec: not a laboratory job kind");
  }
  if (!written.ok()) return written;
  sum.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return sum;
}

}  // namespace graindem::jobs
