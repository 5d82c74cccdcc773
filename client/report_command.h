// `graindem report RESULT.h5 -o DIR` and `graindem xdmf FILE.h5...` (docs/report.md,
// docs/visualisation.md).
//
// The report of a graindem HDF5 file (direct shear campaign, single shear result, scene run or
// template library) is written by client/report/ (write_report.h: the whole report;
// figures_*.h: what is drawn of each kind of file; gnuplot.h, html_page.h: drawing and the page).
// `graindem report jobs/ID --server ADDR` first downloads the job's result (FetchResult).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "client/service_commands.h"

namespace graindem::client {

class ReportCommand {
 public:
  explicit ReportCommand(CLI::App& app);
  bool Selected() const { return cmd_->parsed(); }
  int Run() const;

 private:
  CLI::App* cmd_ = nullptr;
  std::string input_;
  std::string output_dir_ = "report";
  std::string compare_;  // --compare: a second campaign file
  ConnectionOptions connection_;
};

class XdmfCommand {
 public:
  explicit XdmfCommand(CLI::App& app);
  bool Selected() const { return cmd_->parsed(); }
  int Run() const;

 private:
  CLI::App* cmd_ = nullptr;
  std::vector<std::string> files_;
};

}  // namespace graindem::client
