// Driving gnuplot: the data files a figure is drawn from, the pieces of its script, and the run
// of report.gp that draws every figure as PNG (pngcairo) and SVG.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "client/report/html_page.h"
#include "engine/core/status.h"

namespace graindem::client::report {

// A gnuplot string literal in single quotes (no escapes are processed inside them).
std::string Quote(const std::string& s);

// "plot a, \ b, …" over the parts, one per line.
std::string Plot(const std::vector<std::string>& parts);

// The k-th colour of the figures' palette (ten, repeating), as "#rrggbb".
std::string Colour(size_t k);

// Writes a data file: a header comment naming the columns (with units), then rows of numbers
// at full precision (%.17g).
class DataFile {
 public:
  DataFile(const std::filesystem::path& dir, const std::string& name, const std::string& header);
  void Row(const std::vector<double>& values);
  void BlankBlock() { out_ << "\n\n"; }  // separates gnuplot data blocks (`index`)
  const std::string& name() const { return name_; }
  bool Close();

 private:
  std::string name_;
  std::ofstream out_;
};

// The script block that draws `fig` on `terminal` into fig.name + "." + ext.
std::string TerminalBlock(const Figure& fig, const std::string& terminal, const std::string& ext);

// Runs `gnuplot report.gp` in `dir`; Internal with gnuplot's output when it fails.
Status RunGnuplot(const std::filesystem::path& dir);

bool GnuplotAvailable();

}  // namespace graindem::client::report
