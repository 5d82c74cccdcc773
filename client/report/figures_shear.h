// Figures and tables of direct shear results (docs/report.md): per test the shear stress,
// dilation and mean friction mobilisation against the shear displacement ratio, a rose diagram
// of the strong-contact normals and the mobilisation distribution at peak; for a campaign also
// the Mohr–Coulomb lines and the void ratios against the normal stress.
#pragma once

#include "engine/core/status.h"

#include <filesystem>

#include "client/report/html_page.h"
#include "engine/io/shear_result.h"

namespace graindem::client::report {

// One test (a graindem.direct_shear file); data files are written into `dir`.
void AddShearTestFigures(const ShearResultFile& file, const std::filesystem::path& dir,
                         Report& rep);

// A campaign (a graindem.direct_shear_campaign file) and each of its tests.
void AddCampaignFigures(const CampaignFile& file, const std::filesystem::path& dir, Report& rep);
// Campaign `b` beside campaign `a` (`graindem report a.h5 --compare b.h5`; e.g. spheres and
// clumps): both Mohr–Coulomb lines in one figure, the tests side by side, the friction angles
// with their difference b − a next to the paper's shape effect, and the strong-contact fabric
// and friction mobilisation of both at peak and at the end of shearing. InvalidArgument when the
// campaigns were not run at the same normal stresses.
Status AddCampaignComparison(const CampaignFile& a, const std::string& label_a,
                             const CampaignFile& b, const std::string& label_b,
                             const std::filesystem::path& dir, Report& rep);

}  // namespace graindem::client::report
