#include "tests/support/liggghts_shear.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "engine/analysis/inertial_number.h"
#include "engine/analysis/void_ratio.h"
#include "engine/physics/plane_wall.h"

namespace graindem::liggghts {
namespace {

namespace fs = std::filesystem;

// An ASCII STL solid of axis-aligned rectangles, each given by its four corners in order.
class Stl {
 public:
  void Rect(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    Tri(a, b, c);
    Tri(a, c, d);
  }
  // The rectangle {x = x0} × [y0, y1] × [z0, z1] (and the like for y, z).
  void X(double x, double y0, double y1, double z0, double z1) {
    Rect({x, y0, z0}, {x, y1, z0}, {x, y1, z1}, {x, y0, z1});
  }
  void Y(double y, double x0, double x1, double z0, double z1) {
    Rect({x0, y, z0}, {x1, y, z0}, {x1, y, z1}, {x0, y, z1});
  }
  void Z(double z, double x0, double x1, double y0, double y1) {
    Rect({x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z});
  }
  Status Write(const fs::path& path, const std::string& name) const {
    std::ofstream f(path);
    f << std::setprecision(17) << "solid " << name << "\n"
      << body_.str() << "endsolid " << name << "\n";
    return f ? Status::Ok() : Internal("liggghts driver: cannot write " + path.string());
  }

 private:
  void Tri(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a).normalized();
    body_ << std::setprecision(17) << " facet normal " << n.x() << " " << n.y() << " " << n.z()
          << "\n  outer loop\n";
    for (const Vec3* p : {&a, &b, &c}) {
      body_ << "   vertex " << p->x() << " " << p->y() << " " << p->z() << "\n";
    }
    body_ << "  endloop\n endfacet\n";
  }
  std::ostringstream body_;
};

// Rows of a `fix ave/time` file: step, then the values.
std::map<long long, std::vector<double>> ReadAveTime(const fs::path& path) {
  std::map<long long, std::vector<double>> rows;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    long long step = 0;
    if (!(row >> step)) continue;
    std::vector<double> v;
    double x = 0.0;
    while (row >> x) v.push_back(x);
    rows[step] = v;
  }
  return rows;
}

std::string RunLiggghts(const fs::path& dir, const std::string& input, int ranks) {
  std::string cmd = "cd '" + dir.string() + "' && ";
  if (ranks > 1) {
    cmd += "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " ";
  }
  cmd += "liggghts -in " + input + " -log " + input + ".log > " + input + ".screen 2>&1";
  return std::system(cmd.c_str()) == 0
             ? ""
             : "liggghts failed; see " + (dir / (input + ".screen")).string();
}

// Sum of LIGGGHTS' "Loop time of …" lines [s].
double LoopSeconds(const fs::path& log_path) {
  std::ifstream log(log_path);
  std::string line;
  double seconds = 0.0;
  while (std::getline(log, line)) {
    if (line.rfind("Loop time of ", 0) == 0) seconds += std::stod(line.substr(13));
  }
  return seconds;
}

// A LIGGGHTS data file of spheres (type 1) in the box [lo, hi].
void WriteSpheres(const fs::path& path, const Vec3& lo, const Vec3& hi, const std::vector<Vec3>& x,
                  const std::vector<Vec3>& v, const std::vector<Vec3>& w,
                  const std::vector<double>& radius, const std::vector<double>& mass) {
  std::ofstream data(path);
  data << std::setprecision(17) << "graindem spheres\n\n"
       << x.size() << " atoms\n2 atom types\n\n"
       << lo.x() << " " << hi.x() << " xlo xhi\n"
       << lo.y() << " " << hi.y() << " ylo yhi\n"
       << lo.z() << " " << hi.z() << " zlo zhi\n\nAtoms\n\n";
  for (size_t i = 0; i < x.size(); ++i) {
    const double r = radius[i];
    const double density = mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
    data << i + 1 << " 1 " << 2.0 * r << " " << density << " " << x[i].x() << " " << x[i].y() << " "
         << x[i].z() << "\n";
  }
  data << "\nVelocities\n\n";
  for (size_t i = 0; i < x.size(); ++i) {
    data << i + 1 << " " << v[i].x() << " " << v[i].y() << " " << v[i].z() << " " << w[i].x() << " "
         << w[i].y() << " " << w[i].z() << "\n";
  }
}

// The material lines of both codes' contact law: type 1 particles, type 2 walls, particle μ
// and particle–wall μ.
std::string MaterialLines(const Material& m, double friction, double wall_friction) {
  std::ostringstream in;
  in << std::setprecision(17) << "fix m_Y all property/global youngsModulus peratomtype "
     << m.youngs_modulus_pa << " " << m.youngs_modulus_pa << "\n"
     << "fix m_nu all property/global poissonsRatio peratomtype " << m.poisson_ratio << " "
     << m.poisson_ratio << "\n"
     << "fix m_e all property/global coefficientRestitution peratomtypepair 2 " << m.restitution
     << " " << m.restitution << " " << m.restitution << " " << m.restitution << "\n"
     << "fix m_mu all property/global coefficientFriction peratomtypepair 2 " << friction << " "
     << wall_friction << " " << wall_friction << " " << wall_friction << "\n"
     << "pair_style gran model hertz tangential history\npair_coeff * *\n";
  return in.str();
}

std::string Header(double skin, const char* data = "data.txt") {
  std::ostringstream in;
  in << std::setprecision(17)
     << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
     << "communicate single vel yes\nunits si\nread_data " << data << "\n"
     << "neighbor " << skin << " bin\nneigh_modify delay 0 every 1 check yes\n";
  return in.str();
}

std::string Gravity(const Vec3& gravity) {
  const double g = gravity.norm();
  if (!(g > 0.0)) return "";
  const Vec3 d = gravity / g;
  std::ostringstream in;
  in << std::setprecision(17) << "fix gravi all gravity " << g << " vector " << d.x() << " "
     << d.y() << " " << d.z() << "\n";
  return in.str();
}

// Σ 2 Y* √(R δ) over the spheres touching the plane z = z_top from below [N/m] (graindem's
// WallServo::ContactStiffness for a top wall of the particles' material).
double TopStiffness(const Material& m, const std::vector<Vec3>& x,
                    const std::vector<double>& radius, double z_top) {
  const double y_eff = m.youngs_modulus_pa / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  double k = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double overlap = radius[i] - (z_top - x[i].z());
    if (overlap > 0.0) k += 2.0 * y_eff * std::sqrt(radius[i] * overlap);
  }
  return k;
}

// The frame of `step` (< 0: the last frame) of a dump of id x y z vx vy vz ωx ωy ωz rows, by
// atom id − 1; false unless that frame holds all n atoms.
bool ReadState(const fs::path& path, size_t n, std::vector<Vec3>* x, std::vector<Vec3>* v,
               std::vector<Vec3>* w, long long step = -1) {
  std::ifstream dump(path);
  std::string line;
  long long frame_step = -1;
  bool found = false, in_atoms = false, wanted = false;
  size_t read = 0;
  while (std::getline(dump, line)) {
    if (line.rfind("ITEM:", 0) == 0) {
      in_atoms = false;
      if (line.rfind("ITEM: TIMESTEP", 0) == 0 && std::getline(dump, line)) {
        if (found && step >= 0) break;  // the wanted frame is complete
        frame_step = std::stoll(line);
      } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
        in_atoms = true;
        wanted = step < 0 || frame_step == step;
        if (wanted) {
          found = true;
          x->assign(n, Vec3::Zero());
          v->assign(n, Vec3::Zero());
          w->assign(n, Vec3::Zero());
          read = 0;
        }
      }
      continue;
    }
    if (!in_atoms || !wanted) continue;
    std::istringstream row(line);
    size_t id = 0;
    Vec3 a, b, c;
    if (!(row >> id >> a.x() >> a.y() >> a.z() >> b.x() >> b.y() >> b.z() >> c.x() >> c.y() >>
          c.z()) ||
        id < 1 || id > n) {
      continue;
    }
    (*x)[id - 1] = a;
    (*v)[id - 1] = b;
    (*w)[id - 1] = c;
    ++read;
  }
  return found && read == n;
}

const char* kDumpColumns = "id x y z vx vy vz omegax omegay omegaz\n";
const char* kDumpFormat = "\"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n";

}  // namespace

StatusOr<ShearBoxRun> RunDirectShear(const Specimen& sp, const ShearBoxOptions& options) {
  const DirectShearOptions& o = options.shear;
  if (o.moving_half != ShearedHalf::kLower) {
    return InvalidArgument(
        "liggghts shear box: moving_half must be lower (the LIGGGHTS servo moves the top platen "
        "along z only and refuses a second motion of the same mesh)");
  }
  if (!(options.time_step > 0.0)) {
    return InvalidArgument("liggghts shear box: time_step must be > 0 s");
  }
  if (sp.bodies.size() == 0 || sp.walls.size() < 2 || sp.members.size() != sp.bodies.size()) {
    return InvalidArgument("liggghts shear box: needs a specimen of spheres (one member per body)");
  }
  if (Status s = ValidateDirectShearOptions(o); !s.ok()) return s;
  fs::create_directories(options.work_dir);
  const fs::path dir(options.work_dir);
  const auto start = std::chrono::steady_clock::now();

  const double lx = sp.box_x_m, ly = sp.box_y_m, area = lx * ly;
  const double zb = sp.walls[kSpecimenBottom].point.z(), zt = sp.walls[kSpecimenTop].point.z();
  const double zm = 0.5 * (zb + zt);
  double r_max = 0.0, r_min = std::numeric_limits<double>::max();
  for (double r : sp.members.radius) {
    r_max = std::max(r_max, r);
    r_min = std::min(r_min, r);
  }
  const double margin = 2.0 * r_max;
  const double wing = o.max_shear_ratio * lx + 2.0 * margin;
  const double upper_top = zt + (zt - zm) + margin;
  const double v = o.shear_velocity_m_s;
  const double dt = options.time_step;
  const double sigma = o.normal_stress_pa > 0.0 ? o.normal_stress_pa : sp.target_stress_pa;
  const double skin = options.neighbor_skin > 0.0 ? options.neighbor_skin : 0.5 * r_min;

  // Meshes (see the header): the lower box carries the moving wing, the upper one the fixed.
  {
    Stl bottom, top, lower, upper;
    bottom.Z(zb, -margin, lx + margin, -margin, ly + margin);
    top.Z(zt, -margin, lx + margin, -margin, ly + margin);
    const double l0 = zb - margin;
    lower.X(0.0, 0.0, ly, l0, zm);
    lower.X(lx, 0.0, ly, l0, zm);
    lower.Y(0.0, 0.0, lx, l0, zm);
    lower.Y(ly, 0.0, lx, l0, zm);
    lower.Z(zm, -wing, 0.0, 0.0, ly);
    upper.X(0.0, 0.0, ly, zm, upper_top);
    upper.X(lx, 0.0, ly, zm, upper_top);
    upper.Y(0.0, 0.0, lx, zm, upper_top);
    upper.Y(ly, 0.0, lx, zm, upper_top);
    upper.Z(zm, lx, lx + wing, 0.0, ly);
    for (auto [stl, name] :
         {std::pair{&bottom, "bottom"}, {&top, "top"}, {&lower, "lower"}, {&upper, "upper"}}) {
      if (Status s = stl->Write(dir / (std::string(name) + ".stl"), name); !s.ok()) return s;
    }
  }

  // Servo gain: graindem's α F / (k_w Δt) per unit relative error, as LIGGGHTS' v_max kp.
  const Material& m = sp.material;
  const double y_eff_wall =
      1.0 / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus_pa);
  double k_w = 0.0;
  for (Index b = 0; b < sp.bodies.size(); ++b) {
    const double r = sp.members.radius[static_cast<size_t>(b)];
    const double overlap = r - (zt - sp.bodies.position[static_cast<size_t>(b)].z());
    if (overlap > 0.0) k_w += 2.0 * y_eff_wall * std::sqrt(r * overlap);
  }
  const double force_target = sigma * area;
  const double v_max = o.servo.max_speed_m_s;
  // No contact yet: approach at v_max (graindem's servo does the same with k_w = 0).
  const double kp = k_w > 0.0 ? o.servo.gain_fraction * force_target / (k_w * dt * v_max) : 1e3;

  // Domain: the box, the wings and their travel, with room for a grain flung out.
  const double travel = o.max_shear_ratio * lx;
  const Vec3 lo(-wing - 2.0 * margin, -2.0 * margin, zb - 3.0 * margin);
  const Vec3 hi(lx + wing + travel + 2.0 * margin, ly + 2.0 * margin, upper_top + 2.0 * margin);
  {
    std::ofstream data(dir / "data.txt");
    data << std::setprecision(17) << "graindem specimen\n\n"
         << sp.bodies.size() << " atoms\n2 atom types\n\n"
         << lo.x() << " " << hi.x() << " xlo xhi\n"
         << lo.y() << " " << hi.y() << " ylo yhi\n"
         << lo.z() << " " << hi.z() << " zlo zhi\n\nAtoms\n\n";
    for (Index b = 0; b < sp.bodies.size(); ++b) {
      const size_t i = static_cast<size_t>(b);
      const Vec3& x = sp.bodies.position[i];
      const double r = sp.members.radius[i];
      const double density = sp.bodies.mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
      data << i + 1 << " 1 " << 2.0 * r << " " << density << " " << x.x() << " " << x.y() << " "
           << x.z() << "\n";
    }
    data << "\nVelocities\n\n";
    for (Index b = 0; b < sp.bodies.size(); ++b) {
      const size_t i = static_cast<size_t>(b);
      const Vec3& u = sp.bodies.velocity[i];
      const Vec3& w = sp.bodies.angular_velocity[i];
      data << i + 1 << " " << u.x() << " " << u.y() << " " << u.z() << " " << w.x() << " " << w.y()
           << " " << w.z() << "\n";
    }
  }

  const long long every =
      std::max<long long>(1, std::llround(o.sample_interval_ratio * lx / (v * dt)));
  long long steps = static_cast<long long>(std::ceil(travel / (v * dt)));
  steps = (steps + every - 1) / every * every;
  const std::string model = "model hertz tangential history";
  std::ostringstream in;
  in << std::setprecision(17)
     << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
     << "communicate single vel yes\nunits si\nread_data data.txt\n"
     << "neighbor " << skin << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "fix m_Y all property/global youngsModulus peratomtype " << m.youngs_modulus_pa << " "
     << m.youngs_modulus_pa << "\n"
     << "fix m_nu all property/global poissonsRatio peratomtype " << m.poisson_ratio << " "
     << m.poisson_ratio << "\n"
     << "fix m_e all property/global coefficientRestitution peratomtypepair 2 " << m.restitution
     << " " << m.restitution << " " << m.restitution << " " << m.restitution
     << "\n"
     // Type 1 particles, type 2 walls: μ_pp = friction, μ_pw = wall_friction.
     << "fix m_mu all property/global coefficientFriction peratomtypepair 2 " << o.friction << " "
     << o.wall_friction << " " << o.wall_friction << " " << o.wall_friction << "\n"
     << "pair_style gran " << model << "\npair_coeff * *\ntimestep " << dt << "\n"
     << "fix bottom all mesh/surface/stress file bottom.stl type 2\n"
     << "fix lower all mesh/surface/stress file lower.stl type 2\n"
     << "fix upper all mesh/surface/stress file upper.stl type 2\n"
     << "fix top all mesh/surface/stress/servo file top.stl type 2 com " << 0.5 * lx << " "
     << 0.5 * ly << " " << zt << " ctrlPV force axis 0 0 -1 target_val " << force_target
     << " vel_max " << v_max << " kp " << kp << "\n"
     << "fix walls all wall/gran " << model << " mesh n_meshes 4 meshes bottom lower upper top\n"
     << "fix move_b all move/mesh mesh bottom linear " << v << " 0 0\n"
     << "fix move_l all move/mesh mesh lower linear " << v << " 0 0\n";
  const double g = sp.gravity.norm();
  if (g > 0.0) {
    const Vec3 d = sp.gravity / g;
    in << "fix gravi all gravity " << g << " vector " << d.x() << " " << d.y() << " " << d.z()
       << "\n";
  }
  // Interval averages of the wall forces (every step, written every `every` steps), and the
  // top platen's height at the end of each interval.
  in << "fix integr all nve/sphere\n"
     << "fix forces all ave/time 1 " << every << " " << every
     << " f_bottom[1] f_lower[1] f_upper[1] f_top[1] f_top[3] f_upper[3] file forces.txt\n"
     << "fix topz all ave/time " << every << " 1 " << every << " f_top[9] file top.txt\n"
     << "thermo_style custom step atoms f_top[3] f_top[9] ke\nthermo_modify norm no lost ignore\n"
     << "thermo " << std::max<long long>(1, steps / 20) << "\nrun " << steps << "\n";
  std::ofstream(dir / "in.shear") << in.str();
  if (std::string err = RunLiggghts(dir, "in.shear", options.mpi_ranks); !err.empty()) {
    return Internal(err);
  }

  ShearBoxRun run;
  run.wall_stiffness_n_m = k_w;
  run.servo_kp = kp;
  run.loop_seconds = LoopSeconds(dir / "in.shear.log");
  const auto forces = ReadAveTime(dir / "forces.txt");
  const auto topz = ReadAveTime(dir / "top.txt");
  ShearResult& r = run.result;
  r.options = o;
  r.options.checkpoints = {};
  r.normal_stress_target_pa = sigma;
  r.bodies = sp.bodies.size();
  r.time_step_s = dt;
  r.initial_void_ratio = sp.state.void_ratio;
  double solid = 0.0, sum_d = 0.0;
  for (double vol : sp.body_volume_m3) {
    solid += vol;
    sum_d += std::cbrt(6.0 / M_PI * vol);
  }
  const double d_mean = sum_d / static_cast<double>(sp.body_volume_m3.size());
  r.rate.velocity_m_s = v;
  r.rate.height_m = zt - zb;
  r.rate.mean_diameter_m = d_mean;
  r.rate.normal_stress_pa = sigma;
  r.rate.inertial_number = InertialNumber(v / (zt - zb), d_mean, sigma, sp.density_kg_m3);
  const double h0 = zt - zb;
  ShearSample first;
  first.top_wall_z_m = zt;
  first.normal_stress_pa = first.normal_stress_corrected_pa = sigma;
  first.void_ratio = VoidRatio(area * h0, solid);
  r.series.push_back(first);
  for (const auto& [step, f] : forces) {
    if (f.size() < 6 || step <= 0) continue;
    ShearSample s;
    s.time_s = static_cast<double>(step) * dt;
    s.displacement_m = v * s.time_s;
    s.shear_ratio = s.displacement_m / lx;
    const double a_cor = std::max(1e-30, (lx - s.displacement_m) * ly);
    // Particles resist the moving half's +x motion (force on it along −x) and drag the fixed
    // half along +x.
    const double f_moving = -(f[0] + f[1]), f_fixed = f[2] + f[3];
    s.shear_stress_moving_nominal_pa = f_moving / area;
    s.shear_stress_moving_corrected_pa = f_moving / a_cor;
    s.shear_stress_fixed_nominal_pa = f_fixed / area;
    double fs = f_moving;
    if (o.force_measure == ShearForceMeasure::kFixedHalf) fs = f_fixed;
    if (o.force_measure == ShearForceMeasure::kMeanOfHalves) fs = 0.5 * (f_moving + f_fixed);
    s.shear_stress_pa = fs / (o.area == ShearArea::kNominal ? area : a_cor);
    s.normal_stress_pa = f[4] / area;
    s.normal_stress_corrected_pa = f[4] / a_cor;
    s.upper_box_vertical_stress_pa = (f[4] + f[5]) / area;
    const auto z = topz.find(step);
    s.top_wall_z_m = z != topz.end() && !z->second.empty() ? z->second[0] : zt;
    s.volume_change_m3 = area * (s.top_wall_z_m - zt);
    const double height = s.top_wall_z_m - zb;
    s.dilation = (height - h0) / h0;
    s.void_ratio = VoidRatio(area * height, solid);
    s.inertial_number = InertialNumber(v / height, d_mean, s.normal_stress_pa, sp.density_kg_m3);
    r.series.push_back(s);
  }
  if (r.series.size() < 2 || r.series.back().shear_ratio < o.max_shear_ratio - 1e-9) {
    return Internal("liggghts shear box: the series in " + (dir / "forces.txt").string() +
                    " ends before the final shear ratio");
  }
  SummarizeShearSeries(o, &r);
  r.steps = steps;
  // Atoms LIGGGHTS lost: the last thermo row's atom count.
  {
    std::ifstream log(dir / "in.shear.log");
    std::string line;
    bool table = false;
    long long atoms = static_cast<long long>(sp.bodies.size());
    while (std::getline(log, line)) {
      if (line.find("Step Atoms") != std::string::npos) {
        table = true;
        continue;
      }
      if (line.rfind("Loop time", 0) == 0) table = false;
      if (table) {
        std::istringstream row(line);
        long long st = 0, n = 0;
        if (row >> st >> n) atoms = n;
      }
    }
    run.lost_atoms = static_cast<long long>(sp.bodies.size()) - atoms;
    r.escaped_bodies = static_cast<Index>(run.lost_atoms);
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

StatusOr<ConsolidationRun> ConsolidateSample(const LooseSample& sample,
                                             const ConsolidationRunOptions& options) {
  const SpecimenOptions& so = options.specimen;
  const ConsolidationOptions& c = so.consolidation;
  if (Status s = ValidateSpecimenOptions(so); !s.ok()) return s;
  if (!(options.time_step > 0.0)) {
    return InvalidArgument("liggghts consolidation: time_step must be > 0 s");
  }
  const size_t n = static_cast<size_t>(sample.bodies.size());
  if (n == 0 || sample.members.size() != sample.bodies.size()) {
    return InvalidArgument("liggghts consolidation: needs a loose sample of spheres");
  }
  fs::create_directories(options.work_dir);
  const fs::path dir(options.work_dir);
  const auto start = std::chrono::steady_clock::now();
  const double lx = so.box_x_m, ly = so.box_y_m, h = so.height_m, area = lx * ly;
  const double dt = options.time_step, v = c.wall_speed_m_s, sigma = c.target_stress_pa;
  double r_max = 0.0, r_min = std::numeric_limits<double>::max(), solid = 0.0, sum_d = 0.0;
  for (double r : sample.members.radius) {
    r_max = std::max(r_max, r);
    r_min = std::min(r_min, r);
  }
  for (double vol : sample.body_volume_m3) {
    solid += vol;
    sum_d += std::cbrt(6.0 / M_PI * vol);
  }
  const double d_mean = sum_d / static_cast<double>(n);
  const double margin = 2.0 * r_max;
  const double skin = options.neighbor_skin > 0.0 ? options.neighbor_skin : 0.5 * r_min;
  const Vec3 lo(-margin, -margin, -margin), hi(lx + margin, ly + margin, h + margin);
  const std::vector<double>& radius = sample.members.radius;
  const std::vector<double>& mass = sample.bodies.mass;
  const Material& m = so.material;
  const std::string model = "model hertz tangential history";
  std::ostringstream walls;
  walls << std::setprecision(17) << "fix side_x0 all wall/gran " << model
        << " primitive type 2 xplane 0\n"
        << "fix side_x1 all wall/gran " << model << " primitive type 2 xplane " << lx << "\n"
        << "fix side_y0 all wall/gran " << model << " primitive type 2 yplane 0\n"
        << "fix side_y1 all wall/gran " << model << " primitive type 2 yplane " << ly << "\n";
  auto platens = [&](double z_bottom, double z_top) -> Status {
    Stl bottom, top;
    bottom.Z(z_bottom, -margin, lx + margin, -margin, ly + margin);
    top.Z(z_top, -margin, lx + margin, -margin, ly + margin);
    if (Status s = bottom.Write(dir / "bottom.stl", "bottom"); !s.ok()) return s;
    return top.Write(dir / "top.stl", "top");
  };
  const long long max_steps = static_cast<long long>(std::ceil(c.max_time_s / dt));

  // LIGGGHTS gives every contact that exists when a run starts one uncapped tangential damping
  // force (its setup force computation), even with μ = 0: frictionless grains, which can never
  // lose a spin, were left spinning at up to 600 rad/s by a consolidation made of many short
  // runs or of an approach run and a servo run. So the consolidation is one uninterrupted run
  // from the loose sample, with both phases in the platens' velocity variables: the bottom at
  // +v up to step S, the top at −v up to S and after it under graindem's servo law
  //   v_top = −clamp(α (F_target − F_top) / (k_w Δt), ±v_max)
  // (F_top from the last force computation, as graindem's; k_w evaluated once, at S). S, the
  // first step at which the mean of the two platens' stresses reaches the target, and the state
  // at S (for k_w) come from a first run of the approach alone; both runs are the same up to S
  // (serial LIGGGHTS is deterministic). The second run is timed so that the checks (every
  // check_interval_steps after S) fall on its dump steps; it is repeated, twice as long, until
  // the criterion holds or max_time_s is reached.
  WriteSpheres(dir / "data.txt", lo, hi, sample.bodies.position, sample.bodies.velocity,
               sample.bodies.angular_velocity, radius, mass);
  if (Status st = platens(0.0, h); !st.ok()) return st;
  const double force = sigma * area;
  const EquilibriumCriterion& e = c.equilibrium;
  const long long every = e.check_interval_steps;
  // One consolidation run of `steps` steps from step `first`; the approach ends after step
  // `switch_step` (the same step counter), gain = α / (k_w Δt) [m/(s N)].
  auto consolidation = [&](long long first, long long switch_step, long long steps, double gain,
                           long long dump_every) -> Status {
    const double vmax = c.servo.max_speed_m_s;
    std::ostringstream in;
    in << std::setprecision(17) << Header(skin) << MaterialLines(m, c.friction, c.friction)
       << "timestep " << dt << "\n"
       << walls.str() << "reset_timestep " << first << "\n"
       << "fix bottom all mesh/surface/stress file bottom.stl type 2\n"
       << "fix top all mesh/surface/stress file top.stl type 2\n"
       << "fix walls all wall/gran " << model << " mesh n_meshes 2 meshes bottom top\n"
       << "variable zero equal 0\n"
       << "variable on equal step<=" << switch_step << "\n"
       << "variable vb equal " << v
       << "*v_on\n"
       // clamp(x, ±a) = (|x + a| − |x − a|) / 2
       << "variable cmd equal " << gain << "*(" << force << "-f_top[3])\n"
       << "variable vt equal -" << v << "*v_on-(1-v_on)*0.5*(abs(v_cmd+" << vmax << ")-abs(v_cmd-"
       << vmax << "))\n"
       << "fix move_b all move/mesh mesh bottom linear/variable v_zero v_zero v_vb\n"
       << "fix move_t all move/mesh mesh top linear/variable v_zero v_zero v_vt\n"
       << Gravity(so.gravity) << "fix integr all nve/sphere\n"
       << "compute ket all ke\ncompute ker all erotate/sphere\n"
       << "fix record all ave/time 1 1 1 f_top[3] f_bottom[3] v_cmd c_ket c_ker file "
          "consolidation.txt\n"
       << "thermo_style custom step atoms f_top[3] f_bottom[3] c_ket c_ker\n"
       << "thermo_modify norm no lost ignore\nthermo " << std::max<long long>(1, steps / 10)
       << "\ndump d all custom " << dump_every << " consolidation.dump " << kDumpColumns
       << "dump_modify d sort id format " << kDumpFormat << "run " << steps << "\n";
    std::ofstream(dir / "in.consolidation") << in.str();
    if (std::string err = RunLiggghts(dir, "in.consolidation", options.mpi_ranks); !err.empty()) {
      return Internal(err);
    }
    return Status::Ok();
  };
  ConsolidationRun run;
  // 1. The approach alone, first for the length graindem's expected height (e ≈ 0.6) gives,
  // doubled until the stress crosses the target.
  const double h_expected = ExpectedConsolidatedHeight(solid, area);
  long long steps_a =
      std::max<long long>(1000, std::llround(1.3 * std::max(0.0, h - h_expected) / (2.0 * v * dt)));
  long long crossing = -1;
  while (crossing < 0) {
    steps_a = std::min(steps_a, max_steps);
    if (Status st = consolidation(0, max_steps + 1, steps_a, 0.0, steps_a); !st.ok()) return st;
    run.loop_seconds += LoopSeconds(dir / "in.consolidation.log");
    for (const auto& [step, f] : ReadAveTime(dir / "consolidation.txt")) {
      if (f.size() >= 2 && step > 0 && 0.5 * (f[0] - f[1]) / area >= sigma) {
        crossing = step;
        break;
      }
    }
    if (crossing < 0 && steps_a >= max_steps) {
      return FailedPrecondition(
          "liggghts consolidation: the vertical stress did not reach the target within "
          "max_time_s");
    }
    if (crossing < 0) steps_a *= 2;
  }
  // The state at S: the same run again, to S.
  if (crossing != steps_a) {
    if (Status st = consolidation(0, max_steps + 1, crossing, 0.0, crossing); !st.ok()) return st;
    run.loop_seconds += LoopSeconds(dir / "in.consolidation.log");
  }
  run.approach_time_s = static_cast<double>(crossing) * dt;
  const double z_bottom = v * run.approach_time_s;
  const double z_top0 = h - v * run.approach_time_s;
  std::vector<Vec3> x, u, w;
  if (!ReadState(dir / "consolidation.dump", n, &x, &u, &w, crossing)) {
    return Internal("liggghts consolidation: no complete frame at the end of the approach");
  }
  const double k_w = TopStiffness(m, x, radius, z_top0);
  const double gain = k_w > 0.0 ? c.servo.gain_fraction / (k_w * dt) : 1e3 / force;
  run.servo_kp = gain * force / c.servo.max_speed_m_s;  // as LIGGGHTS' kp
  const double y_pp = m.youngs_modulus_pa / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  const double f_star = sigma * d_mean * d_mean;
  const double overlap =
      std::pow(3.0 * f_star / (4.0 * y_pp * std::sqrt(0.25 * d_mean)), 2.0 / 3.0);
  run.elastic_energy_estimate_j = 0.4 * sigma * area * (z_top0 - z_bottom) * overlap / d_mean;

  // 2. Approach and servo in one run; checks at S + k·every, read from the per-step record.
  // Step numbers start at `first` so that S + k·every are multiples of `every` (dump steps).
  const long long first = (every - crossing % every) % every;
  const long long s_abs = first + crossing;
  const long long max_servo = std::max<long long>(every, max_steps - crossing);
  long long steps_b = std::min(max_servo, 20 * every);
  long long done_step = -1, last_step = 0;
  double top_avg = 0.0, bottom_avg = 0.0, kinetic = 0.0, z_top = z_top0;
  for (;;) {
    if (Status st = consolidation(first, s_abs, crossing + steps_b, gain, every); !st.ok()) {
      return st;
    }
    run.loop_seconds += LoopSeconds(dir / "in.consolidation.log");
    const auto record = ReadAveTime(dir / "consolidation.txt");
    double sum_top = 0.0, sum_bottom = 0.0, z = z_top0;
    long long samples = 0;
    int passed = 0;
    for (const auto& [step, f] : record) {
      if (f.size() < 5 || step <= s_abs) continue;
      // In the servo phase the top moves in each step by the command of the step before
      // (F_top of the last force computation), clamped to ±v_max.
      const auto prev = record.find(step - 1);
      if (prev != record.end() && prev->second.size() >= 5) {
        const double vmax = c.servo.max_speed_m_s;
        z -= std::clamp(prev->second[2], -vmax, vmax) * dt;
      }
      sum_top += f[0];
      sum_bottom += f[1];
      ++samples;
      if ((step - s_abs) % every != 0) continue;
      top_avg = sum_top / static_cast<double>(samples) / area;
      bottom_avg = -sum_bottom / static_cast<double>(samples) / area;
      sum_top = sum_bottom = 0.0;
      samples = 0;
      kinetic = f[3] + f[4];
      last_step = step;
      z_top = z;
      const bool ok = std::abs(top_avg - sigma) <= e.stress_tolerance * sigma &&
                      kinetic <= e.max_kinetic_energy_ratio * run.elastic_energy_estimate_j;
      passed = ok ? passed + 1 : 0;
      if (passed >= e.consecutive_checks) {
        done_step = step;
        break;
      }
    }
    if (done_step >= 0 || steps_b >= max_servo) break;
    steps_b = std::min(max_servo, 2 * steps_b);
  }
  const long long end_step = done_step >= 0 ? done_step : last_step;
  if (!ReadState(dir / "consolidation.dump", n, &x, &u, &w, end_step)) {
    return Internal("liggghts consolidation: no complete frame of step " +
                    std::to_string(end_step) + " in consolidation.dump (atoms lost?)");
  }
  run.servo_time_s = static_cast<double>(end_step - s_abs) * dt;
  run.kinetic_energy_j = kinetic;

  Specimen& sp = run.specimen;
  sp.box_x_m = lx;
  sp.box_y_m = ly;
  sp.density_kg_m3 = so.density_kg_m3;
  sp.material = so.material;
  sp.gravity = so.gravity;
  sp.seed = so.seed;
  sp.target_stress_pa = sigma;
  sp.shape_source = "spheres";
  sp.bodies = sample.bodies;
  sp.bodies.position = x;
  sp.bodies.velocity = u;
  sp.bodies.angular_velocity = w;
  sp.members = sample.members;
  sp.shape_names = sample.shape_names;
  sp.body_shape = sample.body_shape;
  sp.body_volume_m3 = sample.body_volume_m3;
  sp.walls = {PlaneWall("bottom", Vec3(0, 0, z_bottom), Vec3::UnitZ()),
              PlaneWall("top", Vec3(0, 0, z_top), -Vec3::UnitZ()),
              PlaneWall("x_min", Vec3::Zero(), Vec3::UnitX()),
              PlaneWall("x_max", Vec3(lx, 0, 0), -Vec3::UnitX()),
              PlaneWall("y_min", Vec3::Zero(), Vec3::UnitY()),
              PlaneWall("y_max", Vec3(0, ly, 0), -Vec3::UnitY())};
  sp.state.height_m = z_top - z_bottom;
  sp.state.top_stress_pa = top_avg;
  sp.state.bottom_stress_pa = bottom_avg;
  sp.state.solid_volume_m3 = solid;
  sp.state.void_ratio = VoidRatio(area * sp.state.height_m, solid);
  sp.state.equilibrium = done_step >= 0;
  sp.run.time_step_s = dt;
  sp.run.approach_time_s = run.approach_time_s;
  sp.run.servo_time_s = run.servo_time_s;
  sp.run.steps = end_step - first;
  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sp.run.wall_seconds = run.wall_seconds;
  return run;
}

}  // namespace graindem::liggghts
