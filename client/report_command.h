// `graindem report RESULT.h5 -o DIR` and `graindem xdmf FILE.h5...` (docs/report.md,
// docs/visualisation.md).
//
// The report reads a graindem HDF5 file (direct shear campaign, single shear result, scene run
// or template library), writes one data file per figure (plain columns, SI units, full
// precision), drives gnuplot (pngcairo and svg terminals) on a script it writes, and writes a
// self-contained DIR/index.html with the figures beside it and the job's parameters in tables.
// `graindem report jobs/ID --server ADDR` first downloads the job's result (FetchResult).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "client/service_commands.h"
#include "engine/core/status.h"

namespace graindem::client {

// Writes the report of `h5_path` into `out_dir` (created if missing; files of the same names
// are replaced, others left alone). Returns the path of index.html. The figures are made in a
// temporary folder and moved into `out_dir` only when gnuplot succeeded for all of them.
StatusOr<std::string> WriteReport(const std::string& h5_path, const std::string& out_dir);

class ReportCommand {
 public:
  explicit ReportCommand(CLI::App& app);
  bool Selected() const { return cmd_->parsed(); }
  int Run() const;

 private:
  CLI::App* cmd_ = nullptr;
  std::string input_;
  std::string output_dir_ = "report";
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
