#include "tests/support/liggghts_driver.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace graindem::liggghts {
namespace {

namespace fs = std::filesystem;

std::string Axis(const Vec3& n, int* axis) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(n[k]) - 1.0) < 1e-12) {
      *axis = k;
      return std::string(1, static_cast<char>('x' + k)) + "plane";
    }
  }
  return "";
}

}  // namespace

bool Available() { return std::system("command -v liggghts > /dev/null 2>&1") == 0; }

StatusOr<Result> Run(const SceneDescription& scene, const Options& o) {
  fs::create_directories(o.work_dir);
  const fs::path dir(o.work_dir);
  // Box: all spheres and walls, with a margin (LIGGGHTS drops atoms that leave a fixed box).
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
  double r_max = 0.0;
  for (const SphereSpec& s : scene.spheres) {
    lo = lo.cwiseMin(s.position);
    hi = hi.cwiseMax(s.position);
    r_max = std::max(r_max, s.radius);
  }
  for (const Wall& w : scene.walls) {
    lo = lo.cwiseMin(w.point);
    hi = hi.cwiseMax(w.point);
  }
  const Vec3 margin = Vec3::Constant(4.0 * r_max) + 0.05 * (hi - lo);
  lo -= margin;
  hi += margin;

  const auto n_types = scene.materials.size();
  {
    std::ofstream data(dir / "data.txt");
    data << std::setprecision(17) << "graindem scene\n\n"
         << scene.spheres.size() << " atoms\n" << n_types << " atom types\n\n"
         << lo.x() << " " << hi.x() << " xlo xhi\n" << lo.y() << " " << hi.y() << " ylo yhi\n"
         << lo.z() << " " << hi.z() << " zlo zhi\n\nAtoms\n\n";
    for (size_t i = 0; i < scene.spheres.size(); ++i) {
      const SphereSpec& s = scene.spheres[i];
      data << i + 1 << " " << s.material + 1 << " " << 2.0 * s.radius << " " << s.density << " "
           << s.position.x() << " " << s.position.y() << " " << s.position.z() << "\n";
    }
    data << "\nVelocities\n\n";
    for (size_t i = 0; i < scene.spheres.size(); ++i) {
      const SphereSpec& s = scene.spheres[i];
      data << i + 1 << " " << s.velocity.x() << " " << s.velocity.y() << " " << s.velocity.z()
           << " " << s.angular_velocity.x() << " " << s.angular_velocity.y() << " "
           << s.angular_velocity.z() << "\n";
    }
  }
  std::ostringstream in;
  in << std::setprecision(17);
  in << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
     << "communicate single vel yes\nunits si\nread_data data.txt\n"
     << "neighbor " << o.neighbor_skin << " bin\nneigh_modify delay 0 every " << o.neighbor_every
     << " check yes\n";
  auto per_type = [&](const char* name, auto get) {
    in << "fix m_" << name << " all property/global " << name << " peratomtype";
    for (const Material& m : scene.materials) in << " " << get(m);
    in << "\n";
  };
  auto per_pair = [&](const char* name, auto get) {
    in << "fix m_" << name << " all property/global " << name << " peratomtypepair " << n_types;
    for (const Material& a : scene.materials) {
      for (const Material& b : scene.materials) in << " " << 0.5 * (get(a) + get(b));
    }
    in << "\n";
  };
  per_type("youngsModulus", [](const Material& m) { return m.youngs_modulus_pa; });
  per_type("poissonsRatio", [](const Material& m) { return m.poisson_ratio; });
  per_pair("coefficientRestitution", [](const Material& m) { return m.restitution; });
  per_pair("coefficientFriction", [](const Material& m) { return m.friction; });
  std::string model = "model hertz tangential history";
  if (scene.rolling_resistance) {
    per_pair("coefficientRollingFriction", [](const Material& m) { return m.rolling_friction; });
    model += " rolling_friction cdt";
  }
  const std::string limit = scene.limit_force ? " limitForce on" : "";
  in << "pair_style gran " << model << limit << "\npair_coeff * *\n"
     << "timestep " << o.time_step << "\n";
  for (size_t w = 0; w < scene.walls.size(); ++w) {
    const Wall& wall = scene.walls[w];
    int axis = -1;
    const std::string prim = Axis(wall.normal, &axis);
    if (wall.kind != WallKind::kPlane || prim.empty() || wall.velocity.squaredNorm() > 0.0) {
      return InvalidArgument("liggghts driver: only fixed axis-aligned plane walls are supported");
    }
    in << "fix wall" << w << " all wall/gran " << model << " primitive type " << wall.material + 1
       << " " << prim << " " << wall.point[axis] << limit << "\n";
  }
  const double g = scene.gravity.norm();
  if (g > 0.0) {
    const Vec3 d = scene.gravity / g;
    in << "fix gravi all gravity " << g << " vector " << d.x() << " " << d.y() << " " << d.z()
       << "\n";
  }
  in << "fix integr all nve/sphere\n"
     << "dump d all custom " << o.steps << " final.dump id x y z vx vy vz omegax omegay omegaz\n"
     << "dump_modify d sort id format \"%d";
  for (int k = 0; k < 9; ++k) in << " %.17g";
  in << "\"\nthermo " << std::max(1LL, o.steps / 10) << "\nrun " << o.steps << "\n";
  std::ofstream(dir / "in.graindem") << in.str();

  std::string cmd = "cd '" + dir.string() + "' && ";
  if (o.mpi_ranks > 1) {
    cmd += "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(o.mpi_ranks) + " ";
  }
  cmd += "liggghts -in in.graindem -log log.txt > screen.txt 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    return Internal("liggghts failed; see " + (dir / "screen.txt").string());
  }
  Result result;
  result.atoms.resize(scene.spheres.size());
  std::ifstream dump(dir / "final.dump");
  std::string line;
  long long step = -1;
  std::vector<AtomState> frame(scene.spheres.size());
  while (std::getline(dump, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      std::getline(dump, line);
      step = std::stoll(line);
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      for (size_t i = 0; i < scene.spheres.size() && std::getline(dump, line); ++i) {
        std::istringstream row(line);
        size_t id = 0;
        AtomState a;
        row >> id >> a.position.x() >> a.position.y() >> a.position.z() >> a.velocity.x() >>
            a.velocity.y() >> a.velocity.z() >> a.angular_velocity.x() >> a.angular_velocity.y() >>
            a.angular_velocity.z();
        if (id >= 1 && id <= frame.size()) frame[id - 1] = a;
      }
      if (step == o.steps) result.atoms = frame;
    }
  }
  if (step != o.steps) return Internal("liggghts: no final state in final.dump");
  std::ifstream log(dir / "log.txt");
  while (std::getline(log, line)) {
    if (line.rfind("Loop time of ", 0) == 0) result.loop_seconds = std::stod(line.substr(13));
  }
  return result;
}

StatusOr<MultisphereBedResult> RunMultisphereBed(const MultisphereBedOptions& o) {
  fs::create_directories(o.work_dir);
  const fs::path dir(o.work_dir);
  const size_t members = o.member_offsets.size();
  if (members == 0 || members != o.member_radii.size() || o.clumps < 1) {
    return InvalidArgument("liggghts driver: a multisphere template needs members and clumps");
  }
  {
    std::ofstream t(dir / "clump.txt");
    t << std::setprecision(17);
    for (size_t m = 0; m < members; ++m) {
      t << o.member_offsets[m].x() << " " << o.member_offsets[m].y() << " "
        << o.member_offsets[m].z() << " " << o.member_radii[m] << "\n";
    }
  }
  const Material& mat = o.material;
  const double margin = 0.2 * o.box.x();
  std::ostringstream in;
  in << std::setprecision(17);
  in << "atom_style sphere\natom_modify map array\nboundary f f f\nnewton off\n"
     << "communicate single vel yes\nunits si\n"
     << "region domain block " << -margin << " " << o.box.x() + margin << " " << -margin << " "
     << o.box.y() + margin << " " << -margin << " " << o.box.z() << " units box\n"
     << "create_box 1 domain\n"
     << "neighbor " << o.neighbor_skin << " bin\nneigh_modify delay 0\n"
     << "fix m1 all property/global youngsModulus peratomtype " << mat.youngs_modulus_pa << "\n"
     << "fix m2 all property/global poissonsRatio peratomtype " << mat.poisson_ratio << "\n"
     << "fix m3 all property/global coefficientRestitution peratomtypepair 1 " << mat.restitution
     << "\n"
     << "fix m4 all property/global coefficientFriction peratomtypepair 1 " << mat.friction << "\n"
     << "pair_style gran model hertz tangential history\npair_coeff * *\n"
     << "timestep " << o.settle_time_step << "\n";
  const std::string model = "model hertz tangential history primitive type 1";
  in << "fix w0 all wall/gran " << model << " zplane 0\n"
     << "fix w1 all wall/gran " << model << " xplane 0\n"
     << "fix w2 all wall/gran " << model << " xplane " << o.box.x() << "\n"
     << "fix w3 all wall/gran " << model << " yplane 0\n"
     << "fix w4 all wall/gran " << model << " yplane " << o.box.y() << "\n"
     << "fix pts1 all particletemplate/multisphere 15485863 atom_type 1 density constant "
     << o.density << " nspheres " << members
     << " ntry 1000000 spheres file clump.txt scale 1.0 type 1\n"
     << "fix pdd1 all particledistribution/discrete 32452843 1 pts1 1.0\n"
     << "region ins block " << o.insert_lo.x() << " " << o.insert_hi.x() << " "
     << o.insert_lo.y() << " " << o.insert_hi.y() << " " << o.insert_lo.z() << " "
     << o.insert_hi.z() << " units box\n"
     << "fix ins all insert/pack seed 49979687 distributiontemplate pdd1 insert_every once "
     << "overlapcheck yes all_in yes particles_in_region " << o.clumps << " region ins\n"
     << "fix ms all multisphere\n"
     << "fix gravi all gravity 98.1 vector 0.0 0.0 -1.0\n"
     << "thermo 1000\nthermo_modify lost ignore\n"
     << "run " << o.fall_steps << "\n"
     << "unfix gravi\nfix gravi2 all gravity 9.81 vector 0.0 0.0 -1.0\n"
     << "dump d all custom " << o.settle_steps << " settled.dump id x y z\n"
     << "dump_modify d sort id format \"%d %.17g %.17g %.17g\"\n"
     << "run " << o.settle_steps << "\nundump d\n"
     << "timestep " << o.time_step << "\nrun " << o.timed_steps << "\n";
  std::ofstream(dir / "in.multisphere") << in.str();
  std::string cmd = "cd '" + dir.string() + "' && ";
  if (o.mpi_ranks > 1) {
    cmd += "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(o.mpi_ranks) + " ";
  }
  cmd += "liggghts -in in.multisphere -log log.txt > screen.txt 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    return Internal("liggghts failed; see " + (dir / "screen.txt").string());
  }
  MultisphereBedResult result;
  std::ifstream dump(dir / "settled.dump");
  std::string line;
  std::vector<Vec3> frame;
  while (std::getline(dump, line)) {
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      std::getline(dump, line);
      frame.assign(std::stoul(line), Vec3::Zero());
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      for (size_t i = 0; i < frame.size() && std::getline(dump, line); ++i) {
        std::istringstream row(line);
        size_t id = 0;
        Vec3 x;
        row >> id >> x.x() >> x.y() >> x.z();
        if (id >= 1 && id <= frame.size()) frame[id - 1] = x;
      }
      result.member_position = frame;  // the last frame: the end of the settling run
    }
  }
  if (result.member_position.empty() || result.member_position.size() % members != 0) {
    return Internal("liggghts: no settled state in " + (dir / "settled.dump").string());
  }
  result.clumps_inserted = static_cast<int>(result.member_position.size() / members);
  std::ifstream log(dir / "log.txt");
  while (std::getline(log, line)) {
    if (line.rfind("Loop time of ", 0) == 0) result.loop_seconds = std::stod(line.substr(13));
  }
  return result;
}

}  // namespace graindem::liggghts
