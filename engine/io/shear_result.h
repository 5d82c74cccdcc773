// Result files of the direct shear test and of a campaign (HDF5; layout in
// docs/direct-shear.md, "Shear result file" and "Campaign file"). Written under a temporary
// name and renamed when complete.
#pragma once

#include <string>

#include "engine/core/status.h"
#include "engine/scenes/campaign.h"
#include "engine/scenes/direct_shear.h"

namespace graindem {

inline constexpr const char* kShearResultFormat = "graindem.direct_shear";
inline constexpr const char* kCampaignFormat = "graindem.direct_shear_campaign";
inline constexpr std::int64_t kShearResultVersion = 1;

Status WriteShearResultFile(const std::string& path, const ShearResult& result);
Status WriteCampaignFile(const std::string& path, const CampaignResult& result);

}  // namespace graindem
