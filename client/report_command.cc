#include "client/report_command.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "client/report/write_report.h"
#include "engine/io/xdmf.h"

namespace graindem::client {

namespace fs = std::filesystem;

ReportCommand::ReportCommand(CLI::App& app) {
  connection_ = ConnectionFromEnvironment();
  cmd_ = app.add_subcommand(
      "report", "figures (PNG, SVG) and an index.html of a result file or of a job on graindemd");
  cmd_->add_option(
          "result", input_,
          "HDF5 file (campaign, shear result, run, template library), or jobs/ID on the server")
      ->required();
  cmd_->add_option("-o,--output", output_dir_, "report folder (default: report)");
  cmd_->add_option("--compare", compare_,
                   "a second campaign file to set beside the first (e.g. clumps beside spheres): "
                   "both Mohr-Coulomb lines, the angles' difference next to the paper's shape "
                   "effect, and both fabrics at peak and at the end");
  AddConnectionOptions(cmd_, connection_);
}

int ReportCommand::Run() const {
  std::string h5 = input_;
  std::error_code ec;
  if (!fs::exists(input_, ec)) {
    if (input_.rfind("jobs/", 0) != 0) {
      spdlog::error("report: '{}' is neither a file nor a job name (jobs/ID)", input_);
      return 3;
    }
    fs::create_directories(output_dir_, ec);
    if (ec) {
      spdlog::error("report: cannot create the folder '{}': {}", output_dir_, ec.message());
      return 2;
    }
    std::string id = input_.substr(5);
    for (char& c : id) {
      if (c == '/') c = '_';
    }
    h5 = (fs::path(output_dir_) / (id + ".h5")).string();
    if (int rc = FetchResult(connection_, input_, h5, 0); rc != 0) return rc;
  }
  auto index = report::WriteReport(h5, output_dir_, compare_);
  if (!index.ok()) {
    spdlog::error("{}", index.status().message());
    switch (index.status().code()) {
      case StatusCode::kInvalidArgument:
        return 2;
      case StatusCode::kNotFound:
        return 3;
      case StatusCode::kFailedPrecondition:
        return 4;
      default:
        return 1;
    }
  }
  std::printf("report: %s\n", fs::absolute(index.value()).string().c_str());
  return 0;
}

XdmfCommand::XdmfCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("xdmf",
                            "write the ParaView sidecar (.xdmf) of existing HDF5 result files");
  cmd_->add_option("files", files_,
                   "HDF5 files (run, specimen, shear result, campaign, template library)")
      ->required();
}

int XdmfCommand::Run() const {
  int rc = 0;
  for (const std::string& f : files_) {
    const Status s = WriteXdmfSidecar(f);
    if (!s.ok()) {
      spdlog::error("{}", s.message());
      rc = s.code() == StatusCode::kNotFound ? 3
                                             : (s.code() == StatusCode::kInvalidArgument ? 2 : 1);
      continue;
    }
    std::printf("xdmf: %s (open in ParaView; see docs/visualisation.md)\n",
                XdmfSidecarPath(f).c_str());
  }
  return rc;
}

}  // namespace graindem::client
