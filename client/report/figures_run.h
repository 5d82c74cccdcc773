// Figures and tables of a scene run file (docs/report.md): kinetic energy, contact count and
// wall forces against time, the run's parameters and the scene as submitted.
#pragma once

#include <filesystem>

#include "client/report/html_page.h"
#include "engine/io/run_file.h"

namespace graindem::client::report {

// Data files are written into `dir`.
void AddRunFigures(const RunFileContents& file, const std::filesystem::path& dir, Report& rep);

}  // namespace graindem::client::report
