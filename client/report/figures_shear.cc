#include "client/report/figures_shear.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "client/report/gnuplot.h"
#include "engine/core/number_text.h"

namespace graindem::client::report {
namespace {

namespace fs = std::filesystem;

struct ShearTest {
  const ShearResult* result = nullptr;
  std::string group;  // where in the file, for the data files' headers: "" or "/tests/test_k"
  std::string tag;    // "" or "test_k"
  std::string label;  // legend text
};

// The snapshots by shear ratio (then name).
std::vector<const MicroSnapshot*> SortedSnapshots(const ShearResult& r) {
  std::vector<const MicroSnapshot*> out;
  for (const MicroSnapshot& m : r.snapshots) out.push_back(&m);
  std::sort(out.begin(), out.end(), [](const MicroSnapshot* a, const MicroSnapshot* b) {
    return a->shear_ratio < b->shear_ratio ||
           (a->shear_ratio == b->shear_ratio && a->label < b->label);
  });
  return out;
}

// "ratio_0.050" → "ratio 0.050" (gnuplot's enhanced text reads "_" as a subscript).
std::string Pretty(std::string s) {
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

// Radial axis of a rose diagram whose largest value is `rmax`: a "nice" step (1, 2, 2.5 or 5
// times a power of ten) giving at most four rings, the range rounded up to a whole step, the
// outer circle drawn, and the ring values written as labels on opaque boxes just below the
// 0° axis so that neither the curves nor each other hide them.
std::string RoseRadialAxis(double rmax) {
  if (!(rmax > 0) || !std::isfinite(rmax)) rmax = 1;
  const int e = static_cast<int>(std::floor(std::log10(rmax / 4)));
  const double p = std::pow(10.0, e);
  double step = 10 * p;
  int decimals = std::max(0, -e - 1);
  for (const double m : {1.0, 2.0, 2.5, 5.0}) {
    if (m * p * 4 >= rmax * (1 - 1e-9)) {
      step = m * p;
      decimals = std::max(0, -e + (m == 2.5 ? 1 : 0));
      break;
    }
  }
  const int rings = static_cast<int>(std::ceil(rmax / step - 1e-9));
  const double top = rings * step;
  std::string s = "set rrange [0:" + Short(top, 6) + "]\nset rtics " + Short(step, 6) + ", " +
                  Short(step, 6) + ", " + Short(top, 6) +
                  " format '' scale 0.5\nset border 0 polar\n"
                  "set style textbox opaque noborder margins 1,0\n";
  for (int k = 1; k <= rings; ++k) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, k * step);
    s += "set label '" + std::string(buf) + "' at first " + Short(k * step, 6) +
         ", first 0 center offset 0,-1 boxed front\n";
  }
  return s;
}

void ShearFigures(const std::vector<ShearTest>& tests, const fs::path& dir, Report& rep) {
  // Series of each test.
  std::vector<std::string> tau, dil, mob;
  for (size_t k = 0; k < tests.size(); ++k) {
    const ShearTest& t = tests[k];
    const std::string s = t.group + "/series/";
    DataFile d(dir, (t.tag.empty() ? std::string("series") : t.tag + "_series") + ".dat",
               "shear_ratio[1] shear_stress_pa[Pa] dilation[1] mean_mobilisation[1] "
               "normal_stress_pa[Pa] void_ratio[1]  (from " +
                   s + ")");
    for (const ShearSample& p : t.result->series) {
      d.Row({p.shear_ratio, p.shear_stress_pa, p.dilation, p.mean_mobilisation, p.normal_stress_pa,
             p.void_ratio});
    }
    d.Close();
    rep.data_files.push_back(d.name());
    const std::string src = Quote(d.name());
    const std::string style = " with lines lw 2 lc rgb '" + Colour(k) + "' title " + Quote(t.label);
    tau.push_back(src + " using ($1*100):($2/1000)" + style);
    dil.push_back(src + " using ($1*100):($3*100)" + style);
    mob.push_back(src + " using ($1*100):4" + style);
  }
  const std::string xr =
      "set xlabel 'shear displacement ratio Δ/L_x [%]'\nset autoscale xfix\nset key left top\n";
  rep.figures.push_back({"shear_stress",
                         "Shear stress τ against the shear displacement ratio (paper Fig. 8a), "
                         "every test.",
                         xr + "set ylabel 'shear stress τ [kPa]'\n" + Plot(tau)});
  rep.figures.push_back({"dilation",
                         "Volumetric dilation ΔV/V<sub>0</sub> (positive = expansion) against the "
                         "shear displacement ratio (paper Fig. 8b).",
                         xr + "set ylabel 'volumetric dilation ΔV/V_0 [%]'\n" + Plot(dil)});
  rep.figures.push_back(
      {"mean_mobilisation",
       "Mean friction mobilisation I<sub>m</sub> = |f<sub>t</sub>|/(μ f<sub>n</sub>) "
       "of the particle contacts against the shear displacement ratio.",
       xr + "set ylabel 'mean friction mobilisation I_m [–]'\nset yrange [0:1]\n" + Plot(mob)});

  // Rose diagrams and I_m distributions.
  std::vector<std::string> im_peak;
  for (size_t k = 0; k < tests.size(); ++k) {
    const ShearTest& t = tests[k];
    const std::vector<const MicroSnapshot*> snaps = SortedSnapshots(*t.result);
    if (snaps.empty()) continue;
    DataFile rose(dir, (t.tag.empty() ? std::string("rose") : t.tag + "_rose") + ".dat",
                  "theta_deg[deg] strong_rose_fraction[1]; one block per snapshot "
                  "(atan2(n_z, n_x) over [0, 180) deg, mirrored to [180, 360))");
    std::vector<std::string> parts;
    Table at{"Strong-contact fabric of " + (t.label.empty() ? std::string("the test") : t.label),
             {"snapshot", "shear ratio [%]", "τ [kPa]", "strong contacts", "threshold f_n [N]",
              "anisotropy a [–]", "a in the shear plane [–]", "principal angle [deg]",
              "mean I_m [–]", "sliding fraction [–]"},
             {}};
    int block = 0;
    double rose_max = 0, rose_width = 0;
    for (const MicroSnapshot* s : snaps) {
      const std::vector<double>& fr = s->strong_rose.fraction;
      const double width = s->strong_rose.bin_width_deg;
      rose_width = width;
      for (const double v : fr) rose_max = std::max(rose_max, v);
      for (int half = 0; half < 2; ++half) {
        for (size_t b = 0; b < fr.size(); ++b) {
          const double lo = half * 180.0 + static_cast<double>(b) * width;
          rose.Row({lo, fr[b]});
          rose.Row({lo + width, fr[b]});
        }
      }
      rose.Row({0.0, fr.empty() ? 0.0 : fr.front()});
      rose.BlankBlock();
      const double a2 = s->strong_fabric.anisotropy_shear_plane;
      parts.push_back(Quote(rose.name()) + " index " + std::to_string(block) +
                      " using 1:2 with lines lw 2 lc rgb '" + Colour(static_cast<size_t>(block)) +
                      "' title " +
                      Quote(Pretty(s->label) + " (Δ/L_x = " + Short(100 * s->shear_ratio, 3) +
                            "%, a_{xz} = " + Short(a2, 3) + ")"));
      ++block;
      at.rows.push_back({s->label, Short(100 * s->shear_ratio, 4),
                         Short(s->shear_stress_pa / 1000, 5), std::to_string(s->strong_contacts),
                         Short(s->strong_threshold_n, 4), Short(s->strong_fabric.anisotropy, 4),
                         Short(a2, 4), Short(s->strong_fabric.principal_angle_shear_plane_deg, 4),
                         Short(s->mobilisation.mean, 4),
                         Short(s->mobilisation.sliding_fraction, 4)});
    }
    rose.Close();
    rep.data_files.push_back(rose.name());
    rep.tables.push_back(at);
    const std::string name = t.tag.empty() ? std::string("rose") : t.tag + "_rose";
    rep.figures.push_back(
        {name,
         "Rose diagram of the strong-contact normals (the contacts with the largest normal forces, "
         "share strong_fraction) "
         "in the shear plane x–z, share per bin, at the saved shear ratios" +
             (t.label.empty() ? std::string() : " — " + Html(t.label)) +
             "; a<sub>xz</sub> is the anisotropy intensity in that plane (paper Fig. 11).",
         "set polar\nset angles degrees\nunset xtics\nunset ytics\n"
         "set size square\nset grid polar 30 lt 1 lc rgb '#c8c8c8' dt 3\n" +
             RoseRadialAxis(rose_max) +
             "set ttics 0, 30 format '%.0f°'\nset key below vertical\n"
             "set title 'share of strong contacts per " +
             Short(rose_width, 3) + "° bin [–] against θ = atan2(n_z, n_x)'\n" + Plot(parts),
         true});

    // I_m distribution at peak.
    for (const MicroSnapshot* s : snaps) {
      if (s->label != "peak") continue;
      const std::string g = t.group + "/snapshots/peak";
      const std::vector<double>& p = s->mobilisation.probability;
      const std::vector<double>& dens = s->mobilisation.density;
      DataFile d(dir,
                 (t.tag.empty() ? std::string("mobilisation_peak") : t.tag + "_mobilisation_peak") +
                     ".dat",
                 "I_m_low[1] I_m_high[1] probability[1] density[1]  (from " + g + ")");
      const double w = p.empty() ? 1.0 : 1.0 / static_cast<double>(p.size());
      for (size_t b = 0; b < p.size(); ++b) {
        d.Row({static_cast<double>(b) * w, static_cast<double>(b + 1) * w, p[b],
               b < dens.size() ? dens[b] : 0.0});
      }
      d.Close();
      rep.data_files.push_back(d.name());
      im_peak.push_back(Quote(d.name()) + " using (($1+$2)/2):3 with histeps lw 2 lc rgb '" +
                        Colour(k) + "' title " +
                        Quote(t.label.empty() ? std::string("peak") : t.label));
    }
  }
  if (!im_peak.empty()) {
    rep.figures.push_back(
        {"mobilisation_peak",
         "Distribution of the friction mobilisation I<sub>m</sub> of the particle "
         "contacts at peak shear stress (share per bin; I<sub>m</sub> = 1: sliding).",
         "set xlabel 'friction mobilisation I_m [–]'\nset ylabel 'share of contacts [–]'\n"
         "set xrange [0:1]\nset yrange [0:*]\nset key left top\n" +
             Plot(im_peak)});
  }
}

}  // namespace

void AddShearTestFigures(const ShearResultFile& file, const fs::path& dir, Report& rep) {
  const double sn = file.result.normal_stress_target_pa;
  ShearFigures({{&file.result, "", "", "σ_n = " + Short(sn / 1000, 4) + " kPa"}}, dir, rep);
  rep.tables.push_back(AttributeTable("Test parameters and results", file.attributes));
}

void AddCampaignFigures(const CampaignFile& file, const fs::path& dir, Report& rep) {
  std::vector<double> sn, peak, res, e0, e_end;
  std::vector<ShearTest> tests;
  for (size_t k = 0; k < file.tests.size(); ++k) {
    const CampaignFileTest& c = file.tests[k];
    const ShearResult& r = c.shear.result;
    sn.push_back(c.normal_stress_pa);
    peak.push_back(r.peak_shear_stress_pa);
    res.push_back(r.residual_shear_stress_pa);
    e0.push_back(c.specimen_void_ratio);
    tests.push_back({&r, "/tests/test_" + std::to_string(k), "test_" + std::to_string(k),
                     "σ_n = " + Short(sn[k] / 1000, 4) + " kPa"});
    e_end.push_back(r.series.empty() ? 0.0 : r.series.back().void_ratio);
  }
  DataFile d(dir, "mohr_coulomb.dat",
             "normal_stress_pa[Pa] peak_shear_stress_pa[Pa] residual_shear_stress_pa[Pa] "
             "initial_void_ratio[1] final_void_ratio[1]  (from /table and /tests/test_k/series)");
  for (size_t k = 0; k < sn.size(); ++k) {
    d.Row({sn[k], peak[k], res[k], e0[k], k < e_end.size() ? e_end[k] : 0.0});
  }
  d.Close();
  rep.data_files.push_back(d.name());
  const double phi_p = file.peak_fit.friction_angle_deg, c_p = file.peak_fit.cohesion_pa;
  const double phi_r = file.residual_fit.friction_angle_deg, c_r = file.residual_fit.cohesion_pa;
  const double r2_p = file.peak_fit.r_squared, r2_r = file.residual_fit.r_squared;
  const double smax = sn.empty() ? 1.0 : *std::max_element(sn.begin(), sn.end());
  const double deg = M_PI / 180.0;
  // Built piece by piece: GCC 12 takes `"(" + ExactNumberText(…)` for an overlapping memcpy
  // (-Wrestrict, a known false positive).
  auto line = [&](double phi, double c) {
    std::string s = "(";
    s += ExactNumberText(c / 1000);
    s += " + x*";
    s += ExactNumberText(std::tan(phi * deg));
    return s + ")";
  };
  const std::string src = Quote(d.name());
  rep.figures.push_back(
      {"mohr_coulomb",
       "Peak and residual shear stress against normal stress with the Mohr–Coulomb lines "
       "τ = c + σ<sub>n</sub> tan φ fitted through them (paper Fig. 10).",
       "set xlabel 'normal stress σ_n [kPa]'\nset ylabel 'shear stress τ [kPa]'\n"
       "set xrange [0:" +
           ExactNumberText(1.1 * smax / 1000) + "]\nset yrange [0:*]\nset key left top\n" +
           Plot({src + " using ($1/1000):($2/1000) with points pt 7 ps 1.5 lc rgb '#d62728' title "
                       "'peak'",
                 line(phi_p, c_p) + " with lines lw 2 lc rgb '#d62728' title " +
                     Quote("peak: φ = " + Short(phi_p, 4) + "°, c = " + Short(c_p / 1000, 4) +
                           " kPa, R^2 = " + Short(r2_p, 4)),
                 src + " using ($1/1000):($3/1000) with points pt 5 ps 1.5 lc rgb '#1f77b4' title "
                       "'residual'",
                 line(phi_r, c_r) + " with lines lw 2 dt 2 lc rgb '#1f77b4' title " +
                     Quote("residual: φ = " + Short(phi_r, 4) + "°, c = " + Short(c_r / 1000, 4) +
                           " kPa, R^2 = " + Short(r2_r, 4))})});
  rep.figures.push_back(
      {"void_ratio",
       "Void ratio against normal stress: after consolidation (e<sub>0</sub>, before shearing) and "
       "at the end of shearing.",
       "set xlabel 'normal stress σ_n [kPa]'\nset ylabel 'void ratio e [–]'\nset key right top\n" +
           Plot(
               {src + " using ($1/1000):4 with linespoints pt 7 ps 1.5 lw 2 lc rgb '#1f77b4' title "
                      "'after consolidation (e_0)'",
                src + " using ($1/1000):5 with linespoints pt 5 ps 1.5 lw 2 lc rgb '#d62728' title "
                      "'end of shearing'"})});
  Table t{"Campaign results",
          {"test", "σ_n [kPa]", "τ_peak [kPa]", "τ_residual [kPa]", "e_0 [–]",
           "φ_peak of the test [deg]", "max dilation [%]"},
          {}};
  for (size_t k = 0; k < tests.size(); ++k) {
    const ShearResult& r = *tests[k].result;
    t.rows.push_back({tests[k].tag, Short(sn[k] / 1000, 5), Short(peak[k] / 1000, 5),
                      Short(res[k] / 1000, 5), Short(e0[k], 5), Short(r.peak_friction_angle_deg, 4),
                      Short(100 * r.max_dilation, 4)});
  }
  rep.tables.push_back(t);
  rep.tables.push_back({"Mohr–Coulomb fits",
                        {"line", "friction angle φ [deg]", "cohesion intercept c [kPa]", "R² [–]"},
                        {{"peak", Short(phi_p, 5), Short(c_p / 1000, 5), Short(r2_p, 5)},
                         {"residual", Short(phi_r, 5), Short(c_r / 1000, 5), Short(r2_r, 5)}}});
  ShearFigures(tests, dir, rep);
  rep.tables.push_back(AttributeTable("Campaign file attributes", file.attributes));
  if (!tests.empty()) {
    rep.tables.push_back(
        AttributeTable("Shear parameters (test_0)", file.tests[0].shear.attributes));
  }
}

namespace {

// The snapshot labelled "peak", and the one furthest into the shear (the end: residual).
const MicroSnapshot* PeakSnapshot(const ShearResult& r) {
  for (const MicroSnapshot& m : r.snapshots) {
    if (m.label == "peak") return &m;
  }
  return nullptr;
}
const MicroSnapshot* EndSnapshot(const ShearResult& r) {
  const MicroSnapshot* end = nullptr;
  for (const MicroSnapshot& m : r.snapshots) {
    if (m.label != "peak" && (end == nullptr || m.shear_ratio > end->shear_ratio)) end = &m;
  }
  return end;
}

}  // namespace

Status AddCampaignComparison(const CampaignFile& a, const std::string& label_a,
                             const CampaignFile& b, const std::string& label_b,
                             const fs::path& dir, Report& rep) {
  if (a.tests.size() != b.tests.size()) {
    return InvalidArgument("report --compare: the campaigns have " +
                           std::to_string(a.tests.size()) + " and " +
                           std::to_string(b.tests.size()) + " tests");
  }
  for (size_t k = 0; k < a.tests.size(); ++k) {
    if (a.tests[k].normal_stress_pa != b.tests[k].normal_stress_pa) {
      return InvalidArgument("report --compare: test " + std::to_string(k) + " is at " +
                             Short(a.tests[k].normal_stress_pa / 1000, 6) + " kPa in " + label_a +
                             " and " + Short(b.tests[k].normal_stress_pa / 1000, 6) + " kPa in " +
                             label_b + "; compare campaigns at the same normal stresses");
    }
  }
  DataFile d(dir, "compare_mohr_coulomb.dat",
             "normal_stress_pa[Pa] peak_a[Pa] residual_a[Pa] peak_b[Pa] residual_b[Pa]  (a: " +
                 label_a + ", b: " + label_b + ")");
  double smax = 1.0;
  for (size_t k = 0; k < a.tests.size(); ++k) {
    const ShearResult& ra = a.tests[k].shear.result;
    const ShearResult& rb = b.tests[k].shear.result;
    d.Row({a.tests[k].normal_stress_pa, ra.peak_shear_stress_pa, ra.residual_shear_stress_pa,
           rb.peak_shear_stress_pa, rb.residual_shear_stress_pa});
    smax = std::max(smax, a.tests[k].normal_stress_pa);
  }
  d.Close();
  rep.data_files.push_back(d.name());
  const double deg = M_PI / 180.0;
  auto line = [&](const MohrCoulombFit& f) {
    std::string s = "(";
    s += ExactNumberText(f.cohesion_pa / 1000);
    s += " + x*";
    s += ExactNumberText(std::tan(f.friction_angle_deg * deg));
    return s + ")";
  };
  const std::string src = Quote(d.name());
  // Column `col` of the data file against σn, as points of gnuplot type `pt`.
  auto points = [&src](int col, int pt, const char* rgb) {
    std::string s = src;
    s += " using ($1/1000):($" + std::to_string(col) + "/1000) with points pt ";
    s += std::to_string(pt) + " ps 1.3 lc rgb '" + rgb + "' notitle";
    return s;
  };
  auto fit_title = [](const std::string& what, const MohrCoulombFit& f) {
    return Quote(what + ": φ = " + Short(f.friction_angle_deg, 4) + "°, c = " +
                 Short(f.cohesion_pa / 1000, 4) + " kPa");
  };
  rep.figures.push_back(
      {"compare_mohr_coulomb",
       "Peak (solid) and residual (dashed) Mohr–Coulomb lines of " + Html(label_a) +
           " (blue) and " + Html(label_b) + " (red), with the tests' points (paper Fig. 10).",
       "set xlabel 'normal stress σ_n [kPa]'\nset ylabel 'shear stress τ [kPa]'\nset xrange [0:" +
           ExactNumberText(1.1 * smax / 1000) + "]\nset yrange [0:*]\nset key left top\n" +
           Plot({points(2, 7, "#1f77b4"),
                 line(a.peak_fit) + " with lines lw 2 lc rgb '#1f77b4' title " +
                     fit_title(label_a + " peak", a.peak_fit),
                 points(3, 6, "#1f77b4"),
                 line(a.residual_fit) + " with lines lw 2 dt 2 lc rgb '#1f77b4' title " +
                     fit_title(label_a + " residual", a.residual_fit),
                 points(4, 5, "#d62728"),
                 line(b.peak_fit) + " with lines lw 2 lc rgb '#d62728' title " +
                     fit_title(label_b + " peak", b.peak_fit),
                 points(5, 4, "#d62728"),
                 line(b.residual_fit) + " with lines lw 2 dt 2 lc rgb '#d62728' title " +
                     fit_title(label_b + " residual", b.residual_fit)})});

  Table tests{"Tests of " + label_a + " (a) beside " + label_b + " (b)",
              {"σ_n [kPa]", "e_0 a", "e_0 b", "τ_peak a [kPa]", "τ_peak b [kPa]",
               "τ_residual a [kPa]", "τ_residual b [kPa]", "max dilation a [%]",
               "max dilation b [%]"},
              {}};
  for (size_t k = 0; k < a.tests.size(); ++k) {
    const ShearResult& ra = a.tests[k].shear.result;
    const ShearResult& rb = b.tests[k].shear.result;
    tests.rows.push_back({Short(a.tests[k].normal_stress_pa / 1000, 5),
                          Short(a.tests[k].specimen_void_ratio, 4),
                          Short(b.tests[k].specimen_void_ratio, 4),
                          Short(ra.peak_shear_stress_pa / 1000, 5),
                          Short(rb.peak_shear_stress_pa / 1000, 5),
                          Short(ra.residual_shear_stress_pa / 1000, 5),
                          Short(rb.residual_shear_stress_pa / 1000, 5),
                          Short(100 * ra.max_dilation, 4), Short(100 * rb.max_dilation, 4)});
  }
  rep.tables.push_back(tests);
  auto fit_row = [](const char* what, const MohrCoulombFit& fa, const MohrCoulombFit& fb,
                    const char* paper) {
    return std::vector<std::string>{
        what, Short(fa.friction_angle_deg, 4), Short(fb.friction_angle_deg, 4),
        Short(fb.friction_angle_deg - fa.friction_angle_deg, 3), paper,
        Short(fa.cohesion_pa / 1000, 4), Short(fb.cohesion_pa / 1000, 4)};
  };
  rep.tables.push_back(
      {"Friction angles: b − a (the paper's shape effect: clumps − spheres)",
       {"line", "φ a [deg]", "φ b [deg]", "b − a [deg]", "paper: spheres → clumps [deg]",
        "c a [kPa]", "c b [kPa]"},
       {fit_row("peak", a.peak_fit, b.peak_fit, "40 → 52 (+12)"),
        fit_row("residual", a.residual_fit, b.residual_fit, "37 → 43 (+6)")}});
  Table micro{"Strong-contact fabric and friction mobilisation at peak and at the end of "
              "shearing (paper Figs. 11–15)",
              {"σ_n [kPa]", "snapshot", "campaign", "shear ratio [%]", "strong contacts",
               "anisotropy a [–]", "a in the shear plane [–]", "principal angle [deg]",
               "mean I_m [–]", "sliding fraction [–]"},
              {}};
  for (size_t k = 0; k < a.tests.size(); ++k) {
    const ShearResult* r[2] = {&a.tests[k].shear.result, &b.tests[k].shear.result};
    const std::string* label[2] = {&label_a, &label_b};
    for (const char* which : {"peak", "end"}) {
      for (int f = 0; f < 2; ++f) {
        const MicroSnapshot* m =
            std::string(which) == "peak" ? PeakSnapshot(*r[f]) : EndSnapshot(*r[f]);
        if (m == nullptr) continue;
        micro.rows.push_back({Short(a.tests[k].normal_stress_pa / 1000, 5), which, *label[f],
                              Short(100 * m->shear_ratio, 4), std::to_string(m->strong_contacts),
                              Short(m->strong_fabric.anisotropy, 4),
                              Short(m->strong_fabric.anisotropy_shear_plane, 4),
                              Short(m->strong_fabric.principal_angle_shear_plane_deg, 4),
                              Short(m->mobilisation.mean, 4),
                              Short(m->mobilisation.sliding_fraction, 4)});
      }
    }
  }
  rep.tables.push_back(micro);
  return Status::Ok();
}

}  // namespace graindem::client::report
