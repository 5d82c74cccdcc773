#include "server/jobs/lab_checkpoint_file.h"

#include <filesystem>

#include "engine/io/durable_file.h"
#include "server/jobs/binary_codec.h"

namespace graindem::jobs {

namespace {

// Stage 02: the world's state carries the digest of its bodies (WorldState::bodies_digest).
constexpr char kStageMagic[8] = {'G', 'D', 'L', 'A', 'B', 'S', '0', '2'};
constexpr char kTestMagic[8] = {'G', 'D', 'L', 'A', 'B', 'T', '0', '1'};
constexpr char kTrailer[8] = {'G', 'D', 'L', 'A', 'B', 'E', 'N', 'D'};

// The layout guard, with the size of the one struct stored whole (all doubles).
std::uint32_t Layout() {
  static_assert(std::is_trivially_copyable_v<ShearSample>);
  return BinaryLayoutGuard() + static_cast<std::uint32_t>(sizeof(ShearSample)) * 1000;
}

template <class Io, class S>
bool ServoFields(Io& io, S& s) {
  return io.Value(s.stiffness) && io.Value(s.last_stress) && io.Value(s.last_velocity);
}

template <class Io, class S>
bool FabricFields(Io& io, S& f) {
  return io.Value(f.count) && io.Value(f.tensor) && io.Value(f.eigenvalues) &&
         io.Value(f.principal_direction) && io.Value(f.anisotropy) &&
         io.Value(f.anisotropy_shear_plane) && io.Value(f.principal_angle_shear_plane_deg);
}

template <class Io, class S>
bool ContactFields(Io& io, S& c) {
  return io.Value(c.i) && io.Value(c.j) && io.Value(c.body_i) && io.Value(c.body_j) &&
         io.Value(c.point) && io.Value(c.normal) && io.Value(c.overlap) &&
         io.Value(c.normal_force) && io.Value(c.tangential_force);
}

template <class Io, class S>
bool SnapshotFields(Io& io, S& m) {
  return io.Text(m.label) && io.Value(m.shear_ratio) && io.Value(m.shear_stress_pa) &&
         io.Value(m.contacts) && io.Value(m.strong_contacts) && io.Value(m.strong_threshold_n) &&
         FabricFields(io, m.strong_fabric) && FabricFields(io, m.fabric) &&
         io.Array(m.strong_rose.fraction) && io.Array(m.strong_rose.mean_force) &&
         io.Value(m.strong_rose.bin_width_deg) && io.Value(m.mobilisation.mean) &&
         io.Value(m.mobilisation.count) && io.Value(m.mobilisation.sliding_fraction) &&
         io.Array(m.mobilisation.probability) && io.Array(m.mobilisation.density) &&
         List(io, m.force_chains, [&io](auto& c) { return ContactFields(io, c); }) &&
         io.Array(m.strong) && io.Array(m.body_positions);
}

template <class Io, class V>
bool SeriesFields(Io& io, V& series) {
  return List(io, series, [&io](auto& s) { return io.Value(s); });
}

template <class Io, class V>
bool SnapshotList(Io& io, V& snapshots) {
  return List(io, snapshots, [&io](auto& m) { return SnapshotFields(io, m); });
}

template <class Io, class S>
bool ConsolidationFields(Io& io, S& s) {
  return WorldStateFields(io, s.world) && ServoFields(io, s.servo) && io.Value(s.servo_on) &&
         io.Value(s.servo_start_step) && io.Value(s.approach_time_s) &&
         io.Value(s.top_stress_sum_pa) && io.Value(s.bottom_stress_sum_pa) &&
         io.Value(s.stress_samples) && io.Value(s.checks) && io.Value(s.checks_passed) &&
         io.Value(s.last_top_stress_pa) && io.Value(s.last_bottom_stress_pa) &&
         io.Value(s.last_measures.unbalanced_force_ratio) &&
         io.Value(s.last_measures.kinetic_energy_ratio) && io.Value(s.wall_seconds);
}

template <class Io, class S>
bool ShearStageFields(Io& io, S& s) {
  return WorldStateFields(io, s.world) && ServoFields(io, s.servo) && io.Value(s.moving_x0_m) &&
         io.Value(s.top_z0_m) && io.Value(s.next_snapshot) && io.Value(s.moving_force_sum_n) &&
         io.Value(s.fixed_force_sum_n) && io.Value(s.normal_force_sum_n) &&
         io.Value(s.upper_force_sum_n) && io.Value(s.force_samples) &&
         io.Value(s.best_shear_stress_pa) && SnapshotFields(io, s.peak) &&
         SeriesFields(io, s.series) && SnapshotList(io, s.snapshots) && io.Value(s.wall_seconds);
}

template <class Io, class S>
bool ShearResultFields(Io& io, S& r) {
  return SeriesFields(io, r.series) && SnapshotList(io, r.snapshots) &&
         io.Value(r.normal_stress_target_pa) && io.Value(r.peak_shear_stress_pa) &&
         io.Value(r.peak_shear_ratio) && io.Value(r.peak_shear_stress_raw_pa) &&
         io.Value(r.shear_stress_noise_pa) && io.Value(r.residual_shear_stress_pa) &&
         io.Value(r.peak_friction_angle_deg) && io.Value(r.residual_friction_angle_deg) &&
         io.Value(r.max_dilation) && io.Value(r.normal_stress_mean_pa) &&
         io.Value(r.normal_stress_rms_deviation) && io.Value(r.normal_stress_max_deviation) &&
         io.Value(r.initial_void_ratio) && io.Value(r.bodies) && io.Value(r.escaped_bodies) &&
         io.Value(r.time_step_s) && io.Value(r.rayleigh_fraction) && io.Text(r.time_step_rule) &&
         io.Value(r.rate.velocity_m_s) && io.Value(r.rate.height_m) &&
         io.Value(r.rate.mean_diameter_m) && io.Value(r.rate.normal_stress_pa) &&
         io.Value(r.rate.inertial_number) && io.Value(r.rate.from_inertial_number) &&
         io.Value(r.steps) && io.Value(r.wall_seconds);
}

template <class Io, class S>
bool CampaignTestFields(Io& io, S& t) {
  auto& s = t.specimen;
  auto& run = t.specimen_run;
  return io.Value(t.normal_stress_pa) && io.Value(s.height_m) && io.Value(s.top_stress_pa) &&
         io.Value(s.bottom_stress_pa) && io.Value(s.side_stress_x_pa) &&
         io.Value(s.side_stress_y_pa) && io.Value(s.contact_stress_pa) &&
         io.Value(s.solid_volume_m3) && io.Value(s.void_ratio) && io.Value(s.coordination.z) &&
         io.Value(s.coordination.z_mechanical) && io.Value(s.coordination.contacts) &&
         io.Value(s.coordination.rattlers) && io.Value(s.unbalanced_force_ratio) &&
         io.Value(s.kinetic_energy_ratio) && io.Value(s.equilibrium) && io.Value(run.time_step_s) &&
         io.Value(run.rayleigh_time_s) && io.Text(run.time_step_rule) &&
         io.Value(run.approach_time_s) && io.Value(run.servo_time_s) && io.Value(run.steps) &&
         io.Value(run.wall_seconds) && ShearResultFields(io, t.shear);
}

StatusOr<std::string> ReadIfThere(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return NotFound(std::string("no ") + what + " at '" + path + "'");
  return ReadWholeFile(path);
}

Status Corrupt(const std::string& path, const char* what) {
  return Status(StatusCode::kDataLoss,
                path + ": " + what + " truncated, corrupt or of another build");
}

}  // namespace

Status WriteLabStageCheckpoint(const std::string& path, const LabStageCheckpoint& c) {
  if ((c.stage == LabStage::kConsolidation) != (c.consolidation != nullptr) ||
      (c.stage == LabStage::kShear) != (c.shear != nullptr)) {
    return Internal("lab checkpoint: the state does not match its stage");
  }
  BinaryWriter io;
  io.Tag(kStageMagic);
  io.Value(Layout());
  io.Text(c.job_id);
  io.Text(c.spec_digest);
  io.Value(c.test);
  io.Value(c.stage);
  if (c.consolidation) ConsolidationFields(io, *c.consolidation);
  if (c.shear) ShearStageFields(io, *c.shear);
  io.Tag(kTrailer);
  return WriteFileAtomically(path, io.Take());
}

StatusOr<LabStageCheckpoint> ReadLabStageCheckpoint(const std::string& path) {
  StatusOr<std::string> bytes = ReadIfThere(path, "stage checkpoint");
  if (!bytes.ok()) return bytes.status();
  BinaryReader in(bytes.value());
  LabStageCheckpoint c;
  std::uint32_t layout = 0;
  if (!in.Tag(kStageMagic) || !in.Value(layout) || layout != Layout() || !in.Text(c.job_id) ||
      !in.Text(c.spec_digest) || !in.Value(c.test) || !in.Value(c.stage)) {
    return Corrupt(path, "stage checkpoint");
  }
  bool ok = false;
  if (c.stage == LabStage::kConsolidation) {
    auto s = std::make_shared<ConsolidationStageState>();
    ok = ConsolidationFields(in, *s);
    c.consolidation = std::move(s);
  } else if (c.stage == LabStage::kShear) {
    auto s = std::make_shared<ShearStageState>();
    ok = ShearStageFields(in, *s);
    c.shear = std::move(s);
  }
  if (!ok || !in.Tag(kTrailer) || !in.AtEnd()) return Corrupt(path, "stage checkpoint");
  return c;
}

Status WriteCampaignTestFile(const std::string& path, const std::string& job_id,
                             const std::string& spec_digest, const CampaignTest& test) {
  BinaryWriter io;
  io.Tag(kTestMagic);
  io.Value(Layout());
  io.Text(job_id);
  io.Text(spec_digest);
  CampaignTestFields(io, test);
  io.Tag(kTrailer);
  return WriteFileAtomically(path, io.Take());
}

StatusOr<CampaignTest> ReadCampaignTestFile(const std::string& path, const std::string& job_id,
                                            const std::string& spec_digest,
                                            const DirectShearOptions& shear_options) {
  StatusOr<std::string> bytes = ReadIfThere(path, "campaign test");
  if (!bytes.ok()) return bytes.status();
  BinaryReader in(bytes.value());
  std::string id, digest;
  std::uint32_t layout = 0;
  CampaignTest t;
  if (!in.Tag(kTestMagic) || !in.Value(layout) || layout != Layout() || !in.Text(id) ||
      !in.Text(digest) || !CampaignTestFields(in, t) || !in.Tag(kTrailer) || !in.AtEnd()) {
    return Corrupt(path, "campaign test");
  }
  if (id != job_id || digest != spec_digest) {
    return Status(StatusCode::kDataLoss, path + ": a campaign test of '" + id + "', not of '" +
                                             job_id + "' with this spec");
  }
  // As RunDirectShear keeps them: the options given, at the velocity it ran at.
  t.shear.options = shear_options;
  t.shear.options.shear_velocity_m_s = t.shear.rate.velocity_m_s;
  t.shear.options.checkpoints = {};
  return t;
}

}  // namespace graindem::jobs
