#include "client/report/gnuplot.h"

#include <cstdio>
#include <cstdlib>

#include "engine/core/number_text.h"

namespace graindem::client::report {

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string Plot(const std::vector<std::string>& parts) {
  std::string s = "plot ";
  for (size_t k = 0; k < parts.size(); ++k) s += (k ? ", \\\n     " : "") + parts[k];
  return s + "\n";
}

std::string Colour(size_t k) {
  static const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                         "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  return kPalette[k % 10];
}

DataFile::DataFile(const std::filesystem::path& dir, const std::string& name,
                   const std::string& header)
    : name_(name), out_(dir / name) {
  out_ << "# " << header << "\n";
}

void DataFile::Row(const std::vector<double>& values) {
  for (size_t k = 0; k < values.size(); ++k) out_ << (k ? " " : "") << ExactNumberText(values[k]);
  out_ << "\n";
}

bool DataFile::Close() {
  out_.close();
  return static_cast<bool>(out_);
}

std::string TerminalBlock(const Figure& fig, const std::string& terminal, const std::string& ext) {
  const std::string size = fig.square ? "720,860" : "900,560";
  return "reset\nset terminal " + terminal + " size " + size +
         " enhanced font 'DejaVu Sans,12'\n"
         "set output " +
         Quote(fig.name + "." + ext) + "\nset encoding utf8\nset grid\n" + fig.body +
         "unset output\n";
}

Status RunGnuplot(const std::filesystem::path& dir) {
  const std::string cmd = "cd " + Quote(dir.string()) + " && gnuplot report.gp 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return Internal("report: cannot start gnuplot");
  std::string output;
  char buf[4096];
  while (fgets(buf, sizeof buf, pipe) != nullptr) output += buf;
  const int rc = pclose(pipe);
  if (rc != 0) {
    return Internal("report: gnuplot failed (exit status " + std::to_string(rc) + "): " + output);
  }
  return Status::Ok();
}

bool GnuplotAvailable() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

}  // namespace graindem::client::report
