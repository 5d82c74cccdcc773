#include "engine/io/template_library.h"

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <system_error>

#include "engine/io/durable_file.h"
#include "engine/io/h5.h"
#include "engine/shape/real_spherical_harmonics.h"

namespace graindem {
namespace {

void WriteVec3(H5::Group& g, const std::string& name, const Vec3& v, const std::string& units) {
  h5::WriteDataset(g, name, H5::PredType::NATIVE_DOUBLE, {3}, v.data(), units);
}

// Row-major 3×3, as HDF5 readers (h5py, MATLAB transposed) expect for a [3, 3] dataset.
void WriteMat3(H5::Group& g, const std::string& name, const Mat3& m, const std::string& units) {
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> rows = m;
  h5::WriteDataset(g, name, H5::PredType::NATIVE_DOUBLE, {3, 3}, rows.data(), units);
}

Vec3 ReadVec3(const H5::H5File& f, const std::string& path) {
  const std::vector<double> v = h5::ReadDoubles(f, path);
  return Vec3(v.at(0), v.at(1), v.at(2));
}

Mat3 ReadMat3(const H5::H5File& f, const std::string& path) {
  const std::vector<double> v = h5::ReadDoubles(f, path);
  Mat3 m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = v.at(static_cast<size_t>(3 * i + j));
  }
  return m;
}

void WriteSampled(H5::Group& parent, const std::string& name, const SampledMassProperties& s) {
  H5::Group g = parent.createGroup(name);
  h5::WriteAttribute(g, "method", std::string(SamplingMethodName(s.method)));
  h5::WriteAttribute(g, "volume", s.estimate.volume);
  h5::WriteAttribute(g, "volume_standard_error", s.volume_error);
  h5::WriteAttribute(g, "centroid_standard_error", s.centroid_error);
  h5::WriteAttribute(g, "points", static_cast<std::int64_t>(s.points));
  h5::WriteAttribute(g, "points_inside", static_cast<std::int64_t>(s.inside));
  h5::WriteAttribute(g, "replicas", static_cast<std::int64_t>(s.replicas));
  h5::WriteAttribute(g, "seed", static_cast<std::int64_t>(s.seed));
  WriteVec3(g, "centroid", s.estimate.centroid, "m");
  WriteMat3(g, "inertia", s.estimate.inertia, "m^5");
  WriteVec3(g, "principal_moments", s.principal.moments, "m^5");
  WriteVec3(g, "principal_moments_standard_error", s.principal_moment_error, "m^5");
}

SampledMassProperties ReadSampled(const H5::H5File& f, const std::string& path) {
  H5::Group g = f.openGroup(path);
  SampledMassProperties s;
  s.method = h5::ReadStringAttribute(g, "method") == "monte_carlo" ? SamplingMethod::kMonteCarlo
                                                                  : SamplingMethod::kQuasiMonteCarlo;
  s.estimate.volume = h5::ReadDoubleAttribute(g, "volume");
  s.volume_error = h5::ReadDoubleAttribute(g, "volume_standard_error");
  s.centroid_error = h5::ReadDoubleAttribute(g, "centroid_standard_error");
  s.points = h5::ReadInt64Attribute(g, "points");
  s.inside = h5::ReadInt64Attribute(g, "points_inside");
  s.replicas = static_cast<int>(h5::ReadInt64Attribute(g, "replicas"));
  s.seed = static_cast<std::uint64_t>(h5::ReadInt64Attribute(g, "seed"));
  s.estimate.centroid = ReadVec3(f, path + "/centroid");
  s.estimate.inertia = ReadMat3(f, path + "/inertia");
  s.principal = ComputePrincipalFrame(s.estimate.inertia);
  s.principal.moments = ReadVec3(f, path + "/principal_moments");
  s.principal_moment_error = ReadVec3(f, path + "/principal_moments_standard_error");
  return s;
}

void WriteAccuracy(H5::Group& parent, const std::string& name, const ClumpAccuracy& a) {
  H5::Group g = parent.createGroup(name);
  h5::WriteAttribute(g, "volume", a.volume_deviation);
  h5::WriteAttribute(g, "volume_standard_error", a.volume_deviation_error);
  h5::WriteAttribute(g, "principal_moments_mean_abs", a.mean_moment_deviation);
  h5::WriteAttribute(g, "principal_moments_mean_abs_standard_error", a.mean_moment_deviation_error);
  WriteVec3(g, "principal_moments", a.moment_deviation, "1");
}

ClumpAccuracy ReadAccuracy(const H5::H5File& f, const std::string& path) {
  H5::Group g = f.openGroup(path);
  ClumpAccuracy a;
  a.volume_deviation = h5::ReadDoubleAttribute(g, "volume");
  a.volume_deviation_error = h5::ReadDoubleAttribute(g, "volume_standard_error");
  a.mean_moment_deviation = h5::ReadDoubleAttribute(g, "principal_moments_mean_abs");
  a.mean_moment_deviation_error = h5::ReadDoubleAttribute(g, "principal_moments_mean_abs_standard_error");
  a.moment_deviation = ReadVec3(f, path + "/principal_moments");
  return a;
}

void WriteTemplate(H5::Group& templates, const ShapeTemplate& t) {
  H5::Group g = templates.createGroup(t.name);
  h5::WriteAttribute(g, "source", t.source);
  h5::WriteAttribute(g, "build_seconds", t.build_seconds);

  H5::Group sh = g.createGroup("sh");
  h5::WriteAttribute(sh, "degree", static_cast<std::int64_t>(t.surface.degree()));
  h5::WriteAttribute(sh, "basis",
                     std::string("real orthonormal, no Condon-Shortley phase, index n*n+n+m"));
  h5::WriteDataset(sh, "coefficients", H5::PredType::NATIVE_DOUBLE,
                   {static_cast<hsize_t>(t.surface.coefficients().size())},
                   t.surface.coefficients().data(), "m");

  H5::Group gen = g.createGroup("generation");
  h5::WriteAttribute(gen, "mesh_level", static_cast<std::int64_t>(t.mesh_level));
  h5::WriteAttribute(gen, "method", std::string(FillingMethodName(t.method)));
  if (t.method == FillingMethod::kPaper) {
    h5::WriteAttribute(gen, "d_min", t.filling.d_min);
    h5::WriteAttribute(gen, "r_min", t.filling.r_min);
    h5::WriteAttribute(gen, "p_max", t.filling.p_max);
    h5::WriteAttribute(gen, "seed", static_cast<std::int64_t>(t.filling.seed));
    h5::WriteAttribute(gen, "order", std::string(FillingOrderName(t.filling.order)));
    h5::WriteAttribute(gen, "max_spheres", static_cast<std::int64_t>(t.filling.max_spheres));
    h5::WriteAttribute(gen, "sampled_vertices", static_cast<std::int64_t>(t.sampled_vertices));
  } else {
    const OptimizedFillingParameters& o = t.optimized;
    h5::WriteAttribute(gen, "max_spheres", static_cast<std::int64_t>(o.max_spheres));
    h5::WriteAttribute(gen, "r_min", o.r_min);
    h5::WriteAttribute(gen, "protrusion", o.protrusion);
    h5::WriteAttribute(gen, "target_volume_deviation", o.target_volume_deviation);
    h5::WriteAttribute(gen, "target_moment_deviation", o.target_moment_deviation);
    h5::WriteAttribute(gen, "voxels_per_radius", static_cast<std::int64_t>(o.voxels_per_radius));
    h5::WriteAttribute(gen, "iterations", static_cast<std::int64_t>(o.iterations));
    h5::WriteAttribute(gen, "seed", static_cast<std::int64_t>(o.seed));
  }

  std::vector<double> spheres;
  for (const Sphere& s : t.spheres) {
    spheres.insert(spheres.end(), {s.center.x(), s.center.y(), s.center.z(), s.radius});
  }
  h5::WriteDataset(g, "spheres", H5::PredType::NATIVE_DOUBLE, {t.spheres.size(), 4}, spheres.data(), "m");

  H5::Group particle = g.createGroup("particle");
  h5::WriteAttribute(particle, "method", std::string("sh_quadrature_exact"));
  h5::WriteAttribute(particle, "volume", t.particle.volume);
  WriteVec3(particle, "centroid", t.particle.centroid, "m");
  WriteMat3(particle, "inertia", t.particle.inertia, "m^5");
  WriteVec3(particle, "principal_moments", t.particle_frame.moments, "m^5");
  WriteMat3(particle, "principal_axes", t.particle_frame.axes, "1");

  WriteSampled(g, "clump", t.clump);
  WriteSampled(g, "clump_monte_carlo", t.clump_monte_carlo);
  H5::Group dev = g.createGroup("deviation");
  WriteAccuracy(dev, "clump", t.accuracy);
  WriteAccuracy(dev, "clump_monte_carlo", t.accuracy_monte_carlo);

  H5::Group fid = g.createGroup("fidelity");
  h5::WriteAttribute(fid, "iou", t.fidelity.iou);
  h5::WriteAttribute(fid, "iou_standard_error", t.fidelity.iou_standard_error);
  h5::WriteAttribute(fid, "grain_to_clump_max_r_eq", t.fidelity.grain_to_clump);
  h5::WriteAttribute(fid, "clump_to_grain_max_r_eq", t.fidelity.clump_to_grain);
  h5::WriteAttribute(fid, "smallest_member_radius_r_eq", t.fidelity.smallest_radius);

  H5::Group d = g.createGroup("descriptors");
  const ShapeDescriptors& s = t.descriptors;
  h5::WriteAttribute(d, "volume", s.volume);
  h5::WriteAttribute(d, "surface_area", s.surface_area);
  h5::WriteAttribute(d, "equivalent_diameter", s.equivalent_diameter);
  h5::WriteAttribute(d, "sphericity", s.sphericity);
  h5::WriteAttribute(d, "length", s.length);
  h5::WriteAttribute(d, "width", s.width);
  h5::WriteAttribute(d, "thickness", s.thickness);
  h5::WriteAttribute(d, "elongation", s.elongation);
  h5::WriteAttribute(d, "flatness", s.flatness);
  h5::WriteAttribute(d, "convexity", s.convexity);
}

}  // namespace

Status WriteTemplateLibrary(const std::string& path, const std::vector<ShapeTemplate>& templates) {
  std::set<std::string> names;
  for (const ShapeTemplate& t : templates) {
    if (t.name.empty() || t.name.find('/') != std::string::npos || t.name == "." || t.name == "..") {
      return InvalidArgument("template library: invalid template name '" + t.name + "'");
    }
    if (!names.insert(t.name).second) {
      return InvalidArgument("template library: duplicate template name '" + t.name + "'");
    }
  }
  try {
    H5::Exception::dontPrint();
    H5::H5File file(path, H5F_ACC_TRUNC);
    H5::Group root = file.openGroup("/");
    h5::WriteAttribute(root, "format", std::string(kTemplateLibraryFormat));
    h5::WriteAttribute(root, "format_version", kTemplateLibraryVersion);
    h5::WriteAttribute(root, "length_unit", std::string("m"));
    h5::WriteAttribute(root, "inertia_convention",
                       std::string("per unit density, about the centre of mass: "
                                   "integral of (|r|^2 I - r r^T) dV"));
    h5::WriteAttribute(root, "template_count", static_cast<std::int64_t>(templates.size()));
    std::vector<std::string> order;
    H5::Group group = file.createGroup("templates");
    for (const ShapeTemplate& t : templates) {
      WriteTemplate(group, t);
      order.push_back(t.name);
    }
    // Names in insertion order, since HDF5 lists groups alphabetically.
    std::string joined;
    for (const std::string& n : order) joined += n + "\n";
    h5::WriteAttribute(group, "order", joined);
  } catch (const H5::Exception& e) {
    return Internal("template library: cannot write " + path + ": " + e.getDetailMsg());
  }
  return Status::Ok();
}

StatusOr<std::vector<ShapeTemplate>> ReadTemplateLibrary(const std::string& path) {
  std::vector<ShapeTemplate> out;
  try {
    H5::Exception::dontPrint();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return NotFound(path + ": no such template library");
    if (!H5::H5File::isHdf5(path)) return InvalidArgument(path + ": not an HDF5 file");
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    if (!root.attrExists("format") || h5::ReadStringAttribute(root, "format") != kTemplateLibraryFormat) {
      return InvalidArgument(path + ": not a graindem template library (format attribute missing)");
    }
    const std::int64_t version = h5::ReadInt64Attribute(root, "format_version");
    if (version < 1 || version > kTemplateLibraryVersion) {
      return InvalidArgument(path + ": template library format version " + std::to_string(version) +
                             " is not supported (expected 1 to " + std::to_string(kTemplateLibraryVersion) + ")");
    }
    H5::Group group = file.openGroup("templates");
    const std::string joined = h5::ReadStringAttribute(group, "order");
    std::vector<std::string> names;
    for (size_t start = 0; start < joined.size();) {
      const size_t end = joined.find('\n', start);
      if (end == std::string::npos) break;
      if (end > start) names.push_back(joined.substr(start, end - start));
      start = end + 1;
    }
    for (const std::string& name : names) {
      const std::string base = "/templates/" + name;
      H5::Group g = file.openGroup(base);
      ShapeTemplate t;
      t.name = name;
      t.source = h5::ReadStringAttribute(g, "source");
      t.build_seconds = h5::ReadDoubleAttribute(g, "build_seconds");
      H5::Group sh = file.openGroup(base + "/sh");
      const int degree = static_cast<int>(h5::ReadInt64Attribute(sh, "degree"));
      const std::vector<double> c = h5::ReadDoubles(file, base + "/sh/coefficients");
      auto surface = ShSurface::Create(degree, Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size())));
      if (!surface.ok()) return InvalidArgument(path + ": template " + name + ": " + surface.status().message());
      t.surface = surface.value();

      H5::Group gen = file.openGroup(base + "/generation");
      t.mesh_level = static_cast<int>(h5::ReadInt64Attribute(gen, "mesh_level"));
      t.method = FillingMethod::kPaper;  // the only method of version 1
      if (version >= 2) {
        auto method = ParseFillingMethod(h5::ReadStringAttribute(gen, "method"));
        if (!method.ok()) return InvalidArgument(path + ": template " + name + ": " + method.status().message());
        t.method = method.value();
      }
      if (t.method == FillingMethod::kPaper) {
        t.filling.d_min = h5::ReadDoubleAttribute(gen, "d_min");
        t.filling.r_min = h5::ReadDoubleAttribute(gen, "r_min");
        t.filling.p_max = h5::ReadDoubleAttribute(gen, "p_max");
        t.filling.seed = static_cast<std::uint64_t>(h5::ReadInt64Attribute(gen, "seed"));
        auto order = ParseFillingOrder(h5::ReadStringAttribute(gen, "order"));
        if (!order.ok()) return InvalidArgument(path + ": template " + name + ": " + order.status().message());
        t.filling.order = order.value();
        t.filling.max_spheres = static_cast<int>(h5::ReadInt64Attribute(gen, "max_spheres"));
        t.sampled_vertices = static_cast<int>(h5::ReadInt64Attribute(gen, "sampled_vertices"));
      } else {
        OptimizedFillingParameters& o = t.optimized;
        o.max_spheres = static_cast<int>(h5::ReadInt64Attribute(gen, "max_spheres"));
        o.r_min = h5::ReadDoubleAttribute(gen, "r_min");
        o.protrusion = h5::ReadDoubleAttribute(gen, "protrusion");
        o.target_volume_deviation = h5::ReadDoubleAttribute(gen, "target_volume_deviation");
        o.target_moment_deviation = h5::ReadDoubleAttribute(gen, "target_moment_deviation");
        o.voxels_per_radius = static_cast<int>(h5::ReadInt64Attribute(gen, "voxels_per_radius"));
        o.iterations = static_cast<int>(h5::ReadInt64Attribute(gen, "iterations"));
        o.seed = static_cast<std::uint64_t>(h5::ReadInt64Attribute(gen, "seed"));
      }

      std::vector<hsize_t> dims;
      const std::vector<double> s = h5::ReadDoubles(file, base + "/spheres", &dims);
      for (size_t i = 0; i + 3 < s.size(); i += 4) t.spheres.push_back({Vec3(s[i], s[i + 1], s[i + 2]), s[i + 3]});

      H5::Group particle = file.openGroup(base + "/particle");
      t.particle.volume = h5::ReadDoubleAttribute(particle, "volume");
      t.particle.centroid = ReadVec3(file, base + "/particle/centroid");
      t.particle.inertia = ReadMat3(file, base + "/particle/inertia");
      t.particle_frame.moments = ReadVec3(file, base + "/particle/principal_moments");
      t.particle_frame.axes = ReadMat3(file, base + "/particle/principal_axes");
      t.body_origin = t.particle.centroid;
      t.body_axes = t.particle_frame.axes;

      t.clump = ReadSampled(file, base + "/clump");
      t.clump_monte_carlo = ReadSampled(file, base + "/clump_monte_carlo");
      t.accuracy = ReadAccuracy(file, base + "/deviation/clump");
      t.accuracy_monte_carlo = ReadAccuracy(file, base + "/deviation/clump_monte_carlo");
      if (version >= 2) {
        H5::Group fid = file.openGroup(base + "/fidelity");
        t.fidelity.iou = h5::ReadDoubleAttribute(fid, "iou");
        t.fidelity.iou_standard_error = h5::ReadDoubleAttribute(fid, "iou_standard_error");
        t.fidelity.grain_to_clump = h5::ReadDoubleAttribute(fid, "grain_to_clump_max_r_eq");
        t.fidelity.clump_to_grain = h5::ReadDoubleAttribute(fid, "clump_to_grain_max_r_eq");
        t.fidelity.smallest_radius = h5::ReadDoubleAttribute(fid, "smallest_member_radius_r_eq");
        t.fidelity.measured = true;
      } else if (!t.spheres.empty() && t.particle.volume > 0) {
        // Not measured in version 1; the smallest member follows from the spheres.
        const double r_eq = std::cbrt(3.0 * t.particle.volume / (4.0 * std::numbers::pi));
        double smallest = t.spheres.front().radius;
        for (const Sphere& sp : t.spheres) smallest = std::min(smallest, sp.radius);
        t.fidelity.smallest_radius = smallest / r_eq;
      }

      H5::Group d = file.openGroup(base + "/descriptors");
      ShapeDescriptors& sd = t.descriptors;
      sd.volume = h5::ReadDoubleAttribute(d, "volume");
      sd.surface_area = h5::ReadDoubleAttribute(d, "surface_area");
      sd.equivalent_diameter = h5::ReadDoubleAttribute(d, "equivalent_diameter");
      sd.sphericity = h5::ReadDoubleAttribute(d, "sphericity");
      sd.length = h5::ReadDoubleAttribute(d, "length");
      sd.width = h5::ReadDoubleAttribute(d, "width");
      sd.thickness = h5::ReadDoubleAttribute(d, "thickness");
      sd.elongation = h5::ReadDoubleAttribute(d, "elongation");
      sd.flatness = h5::ReadDoubleAttribute(d, "flatness");
      sd.convexity = h5::ReadDoubleAttribute(d, "convexity");
      out.push_back(std::move(t));
    }
  } catch (const H5::Exception& e) {
    return Status(StatusCode::kDataLoss, path + ": unreadable template library: " + e.getDetailMsg());
  }
  return out;
}

StatusOr<TemplateLibraryBuild> BuildTemplateLibrary(const std::vector<TemplateRecipe>& recipes,
                                                    const std::string& path,
                                                    const TemplateLibraryBuildOptions& options) {
  TemplateLibraryBuild out;
  for (size_t k = 0; k < recipes.size(); ++k) {
    if (options.stop) {
      if (Status s = options.stop(); !s.ok()) return s;
    }
    const TemplateRecipe& r = recipes[k];
    std::optional<ShapeTemplate> saved;
    if (options.resume) saved = options.resume(k);
    if (saved.has_value()) {
      out.templates.push_back(std::move(*saved));
      ++out.resumed;
    } else {
      StatusOr<ShapeTemplate> t = BuildShapeTemplate(r.surface, r.name, r.source, options.shape);
      if (!t.ok()) {
        if (!options.skip) {
          return Status(t.status().code() == StatusCode::kInternal
                            ? StatusCode::kInternal
                            : StatusCode::kFailedPrecondition,
                        "template " + r.name + ": " + t.status().message());
        }
        options.skip(k, t.status());
        continue;
      }
      if (options.built) {
        if (Status s = options.built(k, t.value()); !s.ok()) return s;
      }
      out.templates.push_back(std::move(t.value()));
    }
    if (options.progress) options.progress(k + 1, recipes.size(), r.name);
  }
  if (options.stop) {
    if (Status s = options.stop(); !s.ok()) return s;
  }
  if (out.templates.empty()) return FailedPrecondition("no template could be built");
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  if (Status s = WriteTemplateLibrary(tmp, out.templates); !s.ok()) {
    std::filesystem::remove(tmp, ec);  // nothing half-written stays behind
    return s;
  }
  if (Status moved = RenameDurably(tmp, path); !moved.ok()) {
    std::filesystem::remove(tmp, ec);
    return Status(moved.code(), "cannot move the library into place: " + moved.message());
  }
  return out;
}

}  // namespace graindem
