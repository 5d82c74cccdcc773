#include "client/report/figures_templates.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "client/report/gnuplot.h"
#include "engine/core/number_text.h"

namespace graindem::client::report {

namespace fs = std::filesystem;

void AddTemplateFigures(const std::vector<ShapeTemplate>& lib, const fs::path& dir, Report& rep) {
  Table t{"Templates: clump against its SH particle (quasi-Monte Carlo clump sampling)",
          {"template", "spheres", "volume [mm³]", "volume deviation [%]",
           "PMI deviations I1, I2, I3 [%]", "mean |PMI deviation| [%]", "sphericity [–]"},
          {}};
  constexpr size_t kMaxGallery = 24;
  size_t shown = 0;
  for (const ShapeTemplate& tp : lib) {
    const ClumpAccuracy& a = tp.accuracy;
    t.rows.push_back(
        {tp.name, std::to_string(tp.spheres.size()), Short(tp.particle.volume * 1e9, 5),
         Short(100 * a.volume_deviation, 3),
         Short(100 * a.moment_deviation.x(), 3) + ", " + Short(100 * a.moment_deviation.y(), 3) +
             ", " + Short(100 * a.moment_deviation.z(), 3),
         Short(100 * a.mean_moment_deviation, 3), Short(tp.descriptors.sphericity, 4)});
    if (shown >= kMaxGallery) continue;
    std::string safe;
    for (char c : tp.name) safe += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    const std::string stem = "template_" + std::to_string(shown) + "_" + safe;
    // SH surface on a θ–φ grid, in the body frame (x_body = axesᵀ (x_source − origin)) [m].
    DataFile s(dir, stem + "_surface.dat",
               "x_m[m] y_m[m] z_m[m]; body frame; blocks of constant theta");
    const int nt = 24, np = 48;
    for (int i = 0; i <= nt; ++i) {
      const double th = M_PI * i / nt;
      for (int j = 0; j <= np; ++j) {
        const double ph = 2 * M_PI * j / np;
        const Vec3 u(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        const Vec3 x = tp.body_axes.transpose() * (tp.surface.SurfacePoint(u) - tp.body_origin);
        s.Row({x.x(), x.y(), x.z()});
      }
      s.BlankBlock();
    }
    s.Close();
    DataFile c(dir, stem + "_spheres.dat",
               "x_m[m] y_m[m] z_m[m] radius_m[m]; body frame (/templates/<name>/spheres)");
    for (const Sphere& sp : tp.spheres)
      c.Row({sp.center.x(), sp.center.y(), sp.center.z(), sp.radius});
    c.Close();
    rep.data_files.push_back(s.name());
    rep.data_files.push_back(c.name());
    double reach = 0.0;
    for (const Sphere& sp : tp.spheres)
      reach = std::max(reach, (sp.center.norm() + sp.radius) * 1e3);
    reach = std::max(reach, tp.surface.BoundingRadius() * 1e3);
    const std::string r = ExactNumberText(1.05 * reach);
    const std::string axes =
        "set xrange [-" + r + ":" + r + "]\nset yrange [-" + r + ":" + r + "]\nset zrange [-" + r +
        ":" + r +
        "]\nset view equal xyz\nset view 60, 30\nset xlabel 'x [mm]'\n"
        "set ylabel 'y [mm]'\nset zlabel 'z [mm]'\nset ticslevel 0\nunset key\n";
    rep.figures.push_back(
        {stem,
         "<b>" + Html(tp.name) + "</b>: spherical-harmonic surface (degree " +
             std::to_string(tp.surface.degree()) + ", left) and its clump of " +
             std::to_string(tp.spheres.size()) +
             " spheres (right, drawn as discs of their radius), body frame, mm; volume deviation " +
             Short(100 * a.volume_deviation, 3) + " %, mean |PMI deviation| " +
             Short(100 * a.mean_moment_deviation, 3) + " %.",
         "set multiplot layout 1,2\n" + axes +
             "set title 'SH surface'\nset hidden3d\n"
             "splot " +
             Quote(s.name()) +
             " using ($1*1000):($2*1000):($3*1000) with lines lc rgb '#1f77b4' notitle\n"
             "unset hidden3d\nset title 'clump'\n"
             "splot " +
             Quote(c.name()) +
             " using ($1*1000):($2*1000):($3*1000):($4*1000) with circles "
             "lc rgb '#d62728' fs transparent solid 0.3 border notitle\nunset multiplot\n"});
    ++shown;
  }
  if (lib.size() > kMaxGallery) {
    rep.notes.push_back("<p>The gallery shows the first " + std::to_string(kMaxGallery) + " of " +
                        std::to_string(lib.size()) + " templates; the table lists all.</p>");
  }
  rep.tables.push_back(t);
}

}  // namespace graindem::client::report
