#include "client/report/write_report.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "client/report/figures_run.h"
#include "client/report/figures_shear.h"
#include "client/report/figures_templates.h"
#include "client/report/gnuplot.h"
#include "client/report/html_page.h"
#include "engine/io/file_info.h"
#include "engine/io/run_file.h"
#include "engine/io/shear_result.h"
#include "engine/io/template_library.h"

namespace graindem::client::report {

namespace fs = std::filesystem;

StatusOr<std::string> WriteReport(const std::string& h5_path, const std::string& out_dir,
                                  const std::string& compare_path) {
  std::error_code ec;
  if (!fs::is_regular_file(h5_path, ec))
    return NotFound("report: file '" + h5_path + "' does not exist");
  if (!compare_path.empty() && !fs::is_regular_file(compare_path, ec))
    return NotFound("report: --compare file '" + compare_path + "' does not exist");
  if (!GnuplotAvailable()) {
    return Status(StatusCode::kFailedPrecondition,
                  "report: gnuplot is not installed (Debian: apt-get install gnuplot-nox)");
  }
  const fs::path target(out_dir);
  if (fs::exists(target, ec) && !fs::is_directory(target, ec)) {
    return InvalidArgument("report: output '" + out_dir + "' exists and is not a folder");
  }
  fs::create_directories(target, ec);
  if (ec)
    return InvalidArgument("report: cannot create the folder '" + out_dir + "': " + ec.message());
  const fs::path work = target / ".report.tmp";
  fs::remove_all(work, ec);
  fs::create_directories(work, ec);
  if (ec) return Internal("report: cannot create '" + work.string() + "': " + ec.message());

  // A file that cannot be read, or is not a graindem result file, leaves nothing behind.
  auto refuse = [&](const Status& s) {
    fs::remove_all(work, ec);
    return InvalidArgument("report: cannot read " + s.message());
  };
  const StatusOr<std::string> kind = ReadFileFormat(h5_path);
  if (!kind.ok()) return refuse(kind.status());
  const std::string& format = kind.value();
  const std::string file_name = fs::path(h5_path).filename().string();
  Report rep;
  rep.subtitle = "From <code>" + Html(file_name) + "</code> (format <code>" + Html(format) +
                 "</code>). Figures beside this page as SVG and PNG; data files and the gnuplot "
                 "script listed at the end.";
  if (format == kCampaignFormat) {
    const auto file = ReadCampaignFile(h5_path);
    if (!file.ok()) return refuse(file.status());
    rep.title = "Direct shear campaign: " + file_name;
    if (!compare_path.empty()) {
      const std::string other_name = fs::path(compare_path).filename().string();
      const auto other = ReadCampaignFile(compare_path);
      if (!other.ok()) return refuse(other.status());
      rep.title += " beside " + other_name;
      if (Status s = AddCampaignComparison(file.value(), file_name, other.value(), other_name,
                                           work, rep);
          !s.ok()) {
        fs::remove_all(work, ec);
        return s;
      }
    }
    AddCampaignFigures(file.value(), work, rep);
  } else if (!compare_path.empty()) {
    fs::remove_all(work, ec);
    return InvalidArgument("report: --compare takes two campaign files; '" + h5_path +
                           "' is of format '" + format + "'");
  } else if (format == kShearResultFormat) {
    const auto file = ReadShearResultFile(h5_path);
    if (!file.ok()) return refuse(file.status());
    rep.title = "Direct shear test: " + file_name;
    AddShearTestFigures(file.value(), work, rep);
  } else if (format == kRunFileFormat) {
    const auto file = ReadRunFile(h5_path);
    if (!file.ok()) return refuse(file.status());
    rep.title = "Scene run: " + file_name;
    AddRunFigures(file.value(), work, rep);
  } else if (format == kTemplateLibraryFormat) {
    const auto lib = ReadTemplateLibrary(h5_path);
    if (!lib.ok()) return refuse(lib.status());
    rep.title = "Template library: " + file_name;
    AddTemplateFigures(lib.value(), work, rep);
  } else {
    fs::remove_all(work, ec);
    return InvalidArgument("report: '" + h5_path + "' is not a graindem result file (format '" +
                           format +
                           "'; expected graindem.direct_shear_campaign, graindem.direct_shear, "
                           "graindem.run or graindem.template_library)");
  }

  {
    std::ofstream gp(work / "report.gp");
    gp << "# Figures of " << fs::path(h5_path).filename().string()
       << " (graindem report); run: gnuplot report.gp\n";
    for (const Figure& fig : rep.figures) {
      gp << "\n# ---- " << fig.name << "\n"
         << TerminalBlock(fig, "pngcairo", "png") << TerminalBlock(fig, "svg dynamic", "svg");
    }
    if (!gp) {
      fs::remove_all(work, ec);
      return Internal("report: cannot write the gnuplot script");
    }
  }
  if (Status s = RunGnuplot(work); !s.ok()) {
    fs::remove_all(work, ec);
    return s;
  }
  for (const Figure& fig : rep.figures) {
    for (const char* ext : {".png", ".svg"}) {
      if (!fs::exists(work / (fig.name + ext), ec) ||
          fs::file_size(work / (fig.name + ext), ec) == 0) {
        fs::remove_all(work, ec);
        return Internal("report: gnuplot wrote no " + fig.name + ext);
      }
    }
  }
  {
    std::ofstream html(work / "index.html");
    html << IndexHtml(rep);
    if (!html) {
      fs::remove_all(work, ec);
      return Internal("report: cannot write index.html");
    }
  }
  // Everything is there: move it into place (index.html last).
  for (const auto& entry : fs::directory_iterator(work)) {
    if (entry.path().filename() == "index.html") continue;
    fs::rename(entry.path(), target / entry.path().filename(), ec);
    if (ec) return Internal("report: cannot move " + entry.path().string() + ": " + ec.message());
  }
  fs::rename(work / "index.html", target / "index.html", ec);
  if (ec) return Internal("report: cannot move index.html: " + ec.message());
  fs::remove_all(work, ec);
  return (target / "index.html").string();
}

}  // namespace graindem::client::report
