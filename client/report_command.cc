#include "client/report_command.h"

#include <H5Cpp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "engine/core/number_text.h"
#include "engine/io/h5.h"
#include "engine/io/template_library.h"
#include "engine/io/xdmf.h"

namespace graindem::client {
namespace {

namespace fs = std::filesystem;

std::string Short(double v, int digits = 4) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string Html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A gnuplot string literal in single quotes (no escapes are processed inside them).
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// Writes a data file: a header comment naming the columns (with units), then rows.
class DataFile {
 public:
  DataFile(const fs::path& dir, const std::string& name, const std::string& header)
      : name_(name), out_(dir / name) {
    out_ << "# " << header << "\n";
  }
  void Row(const std::vector<double>& values) {
    for (size_t k = 0; k < values.size(); ++k) out_ << (k ? " " : "") << ExactNumberText(values[k]);
    out_ << "\n";
  }
  void BlankBlock() { out_ << "\n\n"; }  // separates gnuplot data blocks (`index`)
  const std::string& name() const { return name_; }
  bool Close() {
    out_.close();
    return static_cast<bool>(out_);
  }

 private:
  std::string name_;
  std::ofstream out_;
};

struct Figure {
  std::string name;     // name.png, name.svg, name.gp body
  std::string caption;  // HTML
  std::string body;     // gnuplot commands after the terminal is set
  bool square = false;
};

struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct Report {
  std::string title, subtitle;
  std::vector<Figure> figures;
  std::vector<Table> tables;
  std::vector<std::string> notes;  // HTML paragraphs
  std::vector<std::string> data_files;
};

// Every scalar attribute of an HDF5 object as name → text.
std::vector<std::pair<std::string, std::string>> Attributes(const H5::H5Object& obj) {
  std::vector<std::pair<std::string, std::string>> out;
  for (int k = 0; k < obj.getNumAttrs(); ++k) {
    H5::Attribute a = obj.openAttribute(static_cast<unsigned>(k));
    const std::string name = a.getName();
    if (a.getSpace().getSimpleExtentNpoints() != 1) continue;
    const H5T_class_t cls = a.getTypeClass();
    std::string value;
    if (cls == H5T_STRING) {
      a.read(a.getStrType(), value);
    } else if (cls == H5T_FLOAT) {
      double v = 0.0;
      a.read(H5::PredType::NATIVE_DOUBLE, &v);
      value = Short(v, 6);
    } else if (cls == H5T_INTEGER) {
      long long v = 0;
      a.read(H5::PredType::NATIVE_LLONG, &v);
      value = std::to_string(v);
    } else {
      continue;
    }
    out.emplace_back(name, value);
  }
  return out;
}

Table AttributeTable(const std::string& title, const H5::H5Object& obj,
                     const std::vector<std::string>& skip = {}) {
  Table t{title, {"parameter (unit in the name)", "value"}, {}};
  for (auto& [name, value] : Attributes(obj)) {
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    t.rows.push_back({name, value});
  }
  return t;
}

bool Has(const H5::H5File& f, const std::string& path) { return h5::PathExists(f, path); }

double Attr(const H5::H5File& f, const std::string& group, const std::string& name) {
  return h5::ReadDoubleAttribute(f.openGroup(group.empty() ? "/" : group), name);
}

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                          "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
std::string Colour(size_t k) { return kPalette[k % 10]; }

// ---- direct shear (one test or a campaign) ------------------------------------------------------

struct ShearTest {
  std::string group;  // "" or "/tests/test_k"
  std::string tag;    // "" or "test_k"
  std::string label;  // legend text
  double normal_stress_pa = 0.0;
};

struct SnapshotRef {
  std::string name;
  double ratio = 0.0;
};

std::vector<SnapshotRef> SnapshotsOf(const H5::H5File& f, const std::string& group) {
  std::vector<SnapshotRef> out;
  const std::string path = group + "/snapshots";
  if (!Has(f, path)) return out;
  H5::Group g = f.openGroup(path);
  for (hsize_t k = 0; k < g.getNumObjs(); ++k) {
    const std::string name = g.getObjnameByIdx(k);
    out.push_back({name, h5::ReadDoubleAttribute(g.openGroup(name), "shear_ratio")});
  }
  std::sort(out.begin(), out.end(), [](const SnapshotRef& a, const SnapshotRef& b) {
    return a.ratio < b.ratio || (a.ratio == b.ratio && a.name < b.name);
  });
  return out;
}

// "ratio_0.050" → "ratio 0.050" (gnuplot's enhanced text reads "_" as a subscript).
std::string Pretty(std::string s) {
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

std::string Plot(const std::vector<std::string>& parts) {
  std::string s = "plot ";
  for (size_t k = 0; k < parts.size(); ++k) s += (k ? ", \\\n     " : "") + parts[k];
  return s + "\n";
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

void ShearFigures(const H5::H5File& f, const std::vector<ShearTest>& tests, const fs::path& dir,
                  Report& rep) {
  // Series of each test.
  std::vector<std::string> tau, dil, mob;
  for (size_t k = 0; k < tests.size(); ++k) {
    const ShearTest& t = tests[k];
    const std::string s = t.group + "/series/";
    const std::vector<double> ratio = h5::ReadDoubles(f, s + "shear_ratio");
    const std::vector<double> stress = h5::ReadDoubles(f, s + "shear_stress_pa");
    const std::vector<double> dilation = h5::ReadDoubles(f, s + "dilation");
    const std::vector<double> im = h5::ReadDoubles(f, s + "mean_mobilisation");
    const std::vector<double> sn = h5::ReadDoubles(f, s + "normal_stress_pa");
    const std::vector<double> e = h5::ReadDoubles(f, s + "void_ratio");
    DataFile d(dir, (t.tag.empty() ? std::string("series") : t.tag + "_series") + ".dat",
               "shear_ratio[1] shear_stress_pa[Pa] dilation[1] mean_mobilisation[1] "
               "normal_stress_pa[Pa] void_ratio[1]  (from " +
                   s + ")");
    for (size_t i = 0; i < ratio.size(); ++i) {
      d.Row({ratio[i], stress[i], dilation[i], im[i], sn[i], e[i]});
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
    const std::vector<SnapshotRef> snaps = SnapshotsOf(f, t.group);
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
    for (const SnapshotRef& s : snaps) {
      const std::string g = t.group + "/snapshots/" + s.name;
      const std::vector<double> fr = h5::ReadDoubles(f, g + "/strong_rose_fraction");
      const double width = Attr(f, g, "rose_bin_width_deg");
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
      const double a2 = Attr(f, g, "strong_fabric_anisotropy_shear_plane");
      parts.push_back(Quote(rose.name()) + " index " + std::to_string(block) +
                      " using 1:2 with lines lw 2 lc rgb '" + Colour(static_cast<size_t>(block)) +
                      "' title " +
                      Quote(Pretty(s.name) + " (Δ/L_x = " + Short(100 * s.ratio, 3) +
                            "%, a_{xz} = " + Short(a2, 3) + ")"));
      ++block;
      H5::Group sg = f.openGroup(g);
      at.rows.push_back(
          {s.name, Short(100 * s.ratio, 4),
           Short(h5::ReadDoubleAttribute(sg, "shear_stress_pa") / 1000, 5),
           std::to_string(h5::ReadInt64Attribute(sg, "strong_contacts")),
           Short(h5::ReadDoubleAttribute(sg, "strong_threshold_n"), 4),
           Short(h5::ReadDoubleAttribute(sg, "strong_fabric_anisotropy"), 4), Short(a2, 4),
           Short(h5::ReadDoubleAttribute(sg, "strong_fabric_principal_angle_shear_plane_deg"), 4),
           Short(h5::ReadDoubleAttribute(sg, "mobilisation_mean"), 4),
           Short(h5::ReadDoubleAttribute(sg, "sliding_fraction"), 4)});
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
    for (const SnapshotRef& s : snaps) {
      if (s.name != "peak") continue;
      const std::string g = t.group + "/snapshots/peak";
      const std::vector<double> p = h5::ReadDoubles(f, g + "/mobilisation_probability");
      const std::vector<double> dens = h5::ReadDoubles(f, g + "/mobilisation_density");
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

void CampaignFigures(const H5::H5File& f, const fs::path& dir, Report& rep) {
  const std::vector<double> sn = h5::ReadDoubles(f, "/table/normal_stress_pa");
  const std::vector<double> peak = h5::ReadDoubles(f, "/table/peak_shear_stress_pa");
  const std::vector<double> res = h5::ReadDoubles(f, "/table/residual_shear_stress_pa");
  const std::vector<double> e0 = h5::ReadDoubles(f, "/table/initial_void_ratio");
  std::vector<ShearTest> tests;
  std::vector<double> e_end;
  for (size_t k = 0; k < sn.size(); ++k) {
    const std::string g = "/tests/test_" + std::to_string(k);
    if (!Has(f, g)) continue;
    tests.push_back(
        {g, "test_" + std::to_string(k), "σ_n = " + Short(sn[k] / 1000, 4) + " kPa", sn[k]});
    const std::vector<double> e = h5::ReadDoubles(f, g + "/series/void_ratio");
    e_end.push_back(e.empty() ? 0.0 : e.back());
  }
  DataFile d(dir, "mohr_coulomb.dat",
             "normal_stress_pa[Pa] peak_shear_stress_pa[Pa] residual_shear_stress_pa[Pa] "
             "initial_void_ratio[1] final_void_ratio[1]  (from /table and /tests/test_k/series)");
  for (size_t k = 0; k < sn.size(); ++k) {
    d.Row({sn[k], peak[k], res[k], e0[k], k < e_end.size() ? e_end[k] : 0.0});
  }
  d.Close();
  rep.data_files.push_back(d.name());
  const double phi_p = Attr(f, "/", "peak_friction_angle_deg"),
               c_p = Attr(f, "/", "peak_cohesion_pa");
  const double phi_r = Attr(f, "/", "residual_friction_angle_deg"),
               c_r = Attr(f, "/", "residual_cohesion_pa");
  const double r2_p = Attr(f, "/", "peak_r_squared"), r2_r = Attr(f, "/", "residual_r_squared");
  const double smax = sn.empty() ? 1.0 : *std::max_element(sn.begin(), sn.end());
  const double deg = M_PI / 180.0;
  auto line = [&](double phi, double c) {
    return "(" + ExactNumberText(c / 1000) + " + x*" + ExactNumberText(std::tan(phi * deg)) + ")";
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
    const std::string& g = tests[k].group;
    t.rows.push_back({tests[k].tag, Short(sn[k] / 1000, 5), Short(peak[k] / 1000, 5),
                      Short(res[k] / 1000, 5), Short(e0[k], 5),
                      Short(Attr(f, g, "peak_friction_angle_deg"), 4),
                      Short(100 * Attr(f, g, "max_dilation"), 4)});
  }
  rep.tables.push_back(t);
  rep.tables.push_back({"Mohr–Coulomb fits",
                        {"line", "friction angle φ [deg]", "cohesion intercept c [kPa]", "R² [–]"},
                        {{"peak", Short(phi_p, 5), Short(c_p / 1000, 5), Short(r2_p, 5)},
                         {"residual", Short(phi_r, 5), Short(c_r / 1000, 5), Short(r2_r, 5)}}});
  ShearFigures(f, tests, dir, rep);
  rep.tables.push_back(AttributeTable("Campaign file attributes", f.openGroup("/")));
  if (!tests.empty())
    rep.tables.push_back(AttributeTable("Shear parameters (test_0)", f.openGroup(tests[0].group)));
}

// ---- scene run files ----------------------------------------------------------------------------

void RunFigures(const H5::H5File& f, const fs::path& dir, Report& rep) {
  const std::vector<double> t = h5::ReadDoubles(f, "/timeseries/time_s");
  const std::vector<double> ket = h5::ReadDoubles(f, "/timeseries/kinetic_energy_translational_J");
  const std::vector<double> ker = h5::ReadDoubles(f, "/timeseries/kinetic_energy_rotational_J");
  const std::vector<std::int64_t> cc = h5::ReadInt64s(f, "/timeseries/contact_count");
  std::vector<hsize_t> wdims;
  const std::vector<double> wf = h5::ReadDoubles(f, "/timeseries/wall_force_N", &wdims);
  const size_t walls = wdims.size() == 3 ? wdims[1] : 0;
  std::string header =
      "time_s[s] kinetic_energy_translational_J[J] kinetic_energy_rotational_J[J] contact_count[1]";
  H5::Group wg = f.openGroup("/walls");
  std::vector<std::string> names;
  {
    std::stringstream ss(wg.attrExists("names") ? h5::ReadStringAttribute(wg, "names")
                                                : std::string());
    std::string n;
    while (std::getline(ss, n, ',')) names.push_back(n);
  }
  for (size_t w = 0; w < walls; ++w)
    header += " wall_" + std::to_string(w) + "_force_magnitude_N[N]";
  DataFile d(dir, "timeseries.dat", header + "  (from /timeseries)");
  for (size_t i = 0; i < t.size(); ++i) {
    std::vector<double> row{t[i], ket[i], ker[i], static_cast<double>(cc[i])};
    for (size_t w = 0; w < walls; ++w) {
      const double* v = &wf[(i * walls + w) * 3];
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
      parts.push_back(src + " using 1:" + std::to_string(5 + w) + " with lines lw 2 lc rgb '" +
                      Colour(w) + "' title " +
                      Quote(w < names.size() ? names[w] : "wall " + std::to_string(w)) +
                      " noenhanced");
    }
    rep.figures.push_back(
        {"wall_forces", "Magnitude of the total force each wall receives from the spheres.",
         "set xlabel 'time t [s]'\nset ylabel 'wall force |F| [N]'\nset key outside right top\n" +
             Plot(parts)});
  }
  rep.tables.push_back(AttributeTable("Run", f.openGroup("/"), {"scene_json"}));
  H5::Group root = f.openGroup("/");
  if (root.attrExists("scene_json")) {
    rep.notes.push_back("<details><summary>Scene (JSON, as submitted)</summary><pre>" +
                        Html(h5::ReadStringAttribute(root, "scene_json")) + "</pre></details>");
  }
}

// ---- template libraries -------------------------------------------------------------------------

void TemplateFigures(const std::string& path, const fs::path& dir, Report& rep) {
  auto lib = ReadTemplateLibrary(path);
  if (!lib.ok()) throw std::runtime_error(lib.status().message());
  Table t{"Templates: clump against its SH particle (quasi-Monte Carlo clump sampling)",
          {"template", "spheres", "volume [mm³]", "volume deviation [%]",
           "PMI deviations I1, I2, I3 [%]", "mean |PMI deviation| [%]", "sphericity [–]"},
          {}};
  constexpr size_t kMaxGallery = 24;
  size_t shown = 0;
  for (const ShapeTemplate& tp : lib.value()) {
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
  if (lib->size() > kMaxGallery) {
    rep.notes.push_back("<p>The gallery shows the first " + std::to_string(kMaxGallery) + " of " +
                        std::to_string(lib->size()) + " templates; the table lists all.</p>");
  }
  rep.tables.push_back(t);
}

// ---- output
// ---------------------------------------------------------------------------------------

std::string TerminalBlock(const Figure& fig, const std::string& terminal, const std::string& ext) {
  const std::string size = fig.square ? "720,860" : "900,560";
  return "reset\nset terminal " + terminal + " size " + size +
         " enhanced font 'DejaVu Sans,12'\n"
         "set output " +
         Quote(fig.name + "." + ext) + "\nset encoding utf8\nset grid\n" + fig.body +
         "unset output\n";
}

std::string IndexHtml(const Report& rep) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
    << Html(rep.title)
    << "</title>\n<style>\nbody{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 "
       "1em;color:#222}\n"
       "figure{margin:2em 0}figure img{max-width:100%;border:1px solid #ddd}\n"
       "figcaption{font-size:0.95em;color:#444}table{border-collapse:collapse;margin:1em "
       "0;font-size:0.9em}\n"
       "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}th{background:#f2f2f2}\n"
       "pre{white-space:pre-wrap;font-size:0.85em;background:#f8f8f8;padding:0.5em}\n</style>\n</"
       "head>\n"
    << "<body>\n<h1>" << Html(rep.title) << "</h1>\n<p>" << rep.subtitle << "</p>\n";
  o << "<h2>Figures</h2>\n";
  for (const Figure& fig : rep.figures) {
    o << "<figure id=\"" << fig.name << "\"><img src=\"" << fig.name << ".svg\" alt=\"" << fig.name
      << "\"><figcaption>" << fig.caption << " <a href=\"" << fig.name
      << ".png\">PNG</a> · <a href=\"" << fig.name << ".svg\">SVG</a></figcaption></figure>\n";
  }
  o << "<h2>Parameters and results</h2>\n";
  for (const Table& t : rep.tables) {
    o << "<h3>" << Html(t.title) << "</h3>\n<table>\n<tr>";
    for (const std::string& h : t.header) o << "<th>" << Html(h) << "</th>";
    o << "</tr>\n";
    for (const auto& row : t.rows) {
      o << "<tr>";
      for (const std::string& c : row) o << "<td>" << Html(c) << "</td>";
      o << "</tr>\n";
    }
    o << "</table>\n";
  }
  for (const std::string& n : rep.notes) o << n << "\n";
  o << "<h2>Data files</h2>\n<p>Each figure is drawn by gnuplot (<code>report.gp</code>) from "
       "these "
       "columns (SI units, full precision; the header line names each column and its "
       "unit):</p>\n<ul>\n";
  for (const std::string& d : rep.data_files)
    o << "<li><a href=\"" << d << "\">" << d << "</a></li>\n";
  o << "</ul>\n"
       "<script>\nwindow.addEventListener('load', function () {\n"
       "  var images = document.querySelectorAll('figure img'), loaded = 0;\n"
       "  images.forEach(function (im) {\n"
       "    if (im.complete && im.naturalWidth > 0) loaded++;\n"
       "    else console.error('figure did not load: ' + im.getAttribute('src'));\n"
       "  });\n"
       "  document.body.setAttribute('data-figures-loaded', loaded + '/' + images.length);\n"
       "});\n</script>\n</body>\n</html>\n";
  return o.str();
}

Status RunGnuplot(const fs::path& dir) {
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

}  // namespace

StatusOr<std::string> WriteReport(const std::string& h5_path, const std::string& out_dir) {
  std::error_code ec;
  if (!fs::is_regular_file(h5_path, ec))
    return NotFound("report: file '" + h5_path + "' does not exist");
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

  Report rep;
  H5::Exception::dontPrint();
  try {
    std::string format;
    {
      H5::H5File f(h5_path, H5F_ACC_RDONLY);
      H5::Group root = f.openGroup("/");
      format = root.attrExists("format") ? h5::ReadStringAttribute(root, "format") : std::string();
      const std::string file_name = fs::path(h5_path).filename().string();
      rep.subtitle =
          "From <code>" + Html(file_name) + "</code> (format <code>" + Html(format) +
          "</code>). Figures beside this page as SVG and PNG; data files and the gnuplot "
          "script listed at the end.";
      if (format == "graindem.direct_shear_campaign") {
        rep.title = "Direct shear campaign: " + file_name;
        CampaignFigures(f, work, rep);
      } else if (format == "graindem.direct_shear") {
        rep.title = "Direct shear test: " + file_name;
        const double sn = Attr(f, "/", "normal_stress_target_pa");
        ShearFigures(f, {{"", "", "σ_n = " + Short(sn / 1000, 4) + " kPa", sn}}, work, rep);
        rep.tables.push_back(AttributeTable("Test parameters and results", f.openGroup("/")));
      } else if (format == "graindem.run") {
        rep.title = "Scene run: " + file_name;
        RunFigures(f, work, rep);
      } else if (format != "graindem.template_library") {
        fs::remove_all(work, ec);
        return InvalidArgument("report: '" + h5_path + "' is not a graindem result file (format '" +
                               format +
                               "'; expected graindem.direct_shear_campaign, graindem.direct_shear, "
                               "graindem.run or graindem.template_library)");
      }
    }
    if (format == "graindem.template_library") {
      rep.title = "Template library: " + fs::path(h5_path).filename().string();
      TemplateFigures(h5_path, work, rep);
    }
  } catch (const H5::Exception& e) {
    fs::remove_all(work, ec);
    return InvalidArgument("report: cannot read '" + h5_path +
                           "': HDF5 error: " + e.getDetailMsg());
  } catch (const std::exception& e) {
    fs::remove_all(work, ec);
    return InvalidArgument("report: cannot read '" + h5_path + "': " + e.what());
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

ReportCommand::ReportCommand(CLI::App& app) {
  connection_ = ConnectionFromEnvironment();
  cmd_ = app.add_subcommand(
      "report", "figures (PNG, SVG) and an index.html of a result file or of a job on graindemd");
  cmd_->add_option(
          "result", input_,
          "HDF5 file (campaign, shear result, run, template library), or jobs/ID on the server")
      ->required();
  cmd_->add_option("-o,--output", output_dir_, "report folder (default: report)");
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
  auto index = WriteReport(h5, output_dir_);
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
