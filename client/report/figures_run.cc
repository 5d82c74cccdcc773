#include "client/report/figures_run.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "client/report/gnuplot.h"

namespace graindem::client::report {

namespace fs = std::filesystem;

void AddRunFigures(const RunFileContents& file, const fs::path& dir, Report& rep) {
  const RunTimeSeries& ts = file.timeseries;
  const std::vector<double>& t = ts.time_s;
  const std::vector<double>& ket = ts.kinetic_energy_translational_j;
  const std::vector<double>& ker = ts.kinetic_energy_rotational_j;
  const std::vector<std::int64_t>& cc = ts.contact_count;
  const size_t walls = ts.walls;
  const std::vector<std::string>& names = file.wall_names;
  std::string header =
      "time_s[s] kinetic_energy_translational_J[J] kinetic_energy_rotational_J[J] contact_count[1]";
  for (size_t w = 0; w < walls; ++w)
    header += " wall_" + std::to_string(w) + "_force_magnitude_N[N]";
  DataFile d(dir, "timeseries.dat", header + "  (from /timeseries)");
  for (size_t i = 0; i < t.size(); ++i) {
    std::vector<double> row{t[i], ket[i], ker[i], static_cast<double>(cc[i])};
    for (size_t w = 0; w < walls; ++w) {
      const Vec3& v = ts.wall_force_n[i][w];
      row.push_back(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    }
    d.Row(row);
  }
  d.Close();
  rep.data_files.push_back(d.name());
  const std::string src = Quote(d.name());
  rep.figures.push_back(
      {"kinetic_energy", "Translational and rotational kinetic energy of all bodies.",
       "set xlabel 'time t [s]'\nset ylabel 'kinetic energy [J]'\nset logscale y\n"
       "set format y '10^{%L}'\nset key right top\n" +
           Plot(
               {src +
                    " using 1:($2>0?$2:NaN) with lines lw 2 lc rgb '#1f77b4' title 'translational'",
                src + " using 1:($3>0?$3:NaN) with lines lw 2 lc rgb '#d62728' title "
                      "'rotational'"})});
  rep.figures.push_back({"contact_count",
                         "Number of contacts (sphere–sphere and sphere–wall) with overlap.",
                         "set xlabel 'time t [s]'\nset ylabel 'contacts [–]'\nset key off\n" +
                             Plot({src + " using 1:4 with lines lw 2 lc rgb '#2ca02c' notitle"})});
  if (walls > 0) {
    std::vector<std::string> parts;
    for (size_t w = 0; w < walls; ++w) {
      parts.push_back(
          src + " using 1:" + std::to_string(5 + w) + " with lines lw 2 lc rgb '" + Colour(w) +
          "' title " +
          Quote(w < names.size() && !names[w].empty() ? names[w] : "wall " + std::to_string(w)) +
          " noenhanced");
    }
    rep.figures.push_back(
        {"wall_forces", "Magnitude of the total force each wall receives from the spheres.",
         "set xlabel 'time t [s]'\nset ylabel 'wall force |F| [N]'\nset key outside right top\n" +
             Plot(parts)});
  }
  rep.tables.push_back(AttributeTable("Run", file.attributes, {"scene_json"}));
  rep.notes.push_back("<details><summary>Scene (JSON, as submitted)</summary><pre>" +
                      Html(file.scene_json) + "</pre></details>");
}

}  // namespace graindem::client::report
