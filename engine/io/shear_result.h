// Result files of the direct shear test and of a campaign (HDF5; layout in
// docs/direct-shear.md, "Shear result file" and "Campaign file"). Written under a temporary
// name and renamed when complete; read back by the readers below (the report reads them).
#pragma once

#include <string>
#include <vector>

#include "engine/analysis/mohr_coulomb.h"
#include "engine/core/status.h"
#include "engine/io/file_info.h"
#include "engine/scenes/campaign.h"
#include "engine/scenes/direct_shear.h"

namespace graindem {

inline constexpr const char* kShearResultFormat = "graindem.direct_shear";
inline constexpr const char* kCampaignFormat = "graindem.direct_shear_campaign";
inline constexpr std::int64_t kShearResultVersion = 1;

Status WriteShearResultFile(const std::string& path, const ShearResult& result);
Status WriteCampaignFile(const std::string& path, const CampaignResult& result);

// A shear result as the file holds it. `result` has every field the writer records; the rest
// keep their defaults: of the options only friction, wall_friction, shear_velocity_m_s,
// max_inertial_number, accuracy ("none" → ""), max_shear_ratio, peak_window_ratio,
// moving_half, force_measure, area, servo gain_fraction and max_speed_m_s, strong_fraction and
// residual_from_ratio; of the rate all but normal_stress_pa (velocity_m_s is
// shear_velocity_m_s, the velocity used); of each fabric all but the eigenvalues; of the
// mobilisation all but count. The snapshots come in the order of their names (the file's
// order) without their force chains (viewers read those through the XDMF sidecar).
struct ShearResultFile {
  ShearResult result;
  FileAttributes attributes;  // of the root (or the test's group), for parameter listings
};

struct CampaignFileTest {
  double normal_stress_pa = 0.0;  // the target σn of the test (/table/normal_stress_pa)
  double specimen_void_ratio = 0.0;
  double specimen_coordination_number = 0.0;
  ShearResultFile shear;  // /tests/test_k
};

struct CampaignFile {
  std::vector<CampaignFileTest> tests;
  MohrCoulombFit peak_fit;  // friction angle, cohesion and R² (slope and points are not stored)
  MohrCoulombFit residual_fit;
  Index bodies = 0;
  double wall_seconds = 0.0;
  FileAttributes attributes;  // of the root
};

// NotFound when there is no file; InvalidArgument when it is not of the kind or cannot be read.
StatusOr<ShearResultFile> ReadShearResultFile(const std::string& path);
StatusOr<CampaignFile> ReadCampaignFile(const std::string& path);

}  // namespace graindem
