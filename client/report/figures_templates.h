// Figures and tables of a template library (docs/report.md): per template its spherical-
// harmonic surface beside its clump (a gallery of the first 24) and a table of every template's
// clump accuracy against its particle.
#pragma once

#include <filesystem>
#include <vector>

#include "client/report/html_page.h"
#include "engine/shape/shape_template.h"

namespace graindem::client::report {

// Data files are written into `dir`.
void AddTemplateFigures(const std::vector<ShapeTemplate>& lib, const std::filesystem::path& dir,
                        Report& rep);

}  // namespace graindem::client::report
