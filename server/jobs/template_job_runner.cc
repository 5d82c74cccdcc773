#include "server/jobs/template_job_runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "engine/core/number_text.h"
#include "engine/io/durable_file.h"
#include "engine/io/template_library.h"
#include "engine/shape/real_spherical_harmonics.h"
#include "engine/shape/sh_fit.h"
#include "server/jobs/checkpoint_file.h"

namespace graindem::jobs {

namespace {

constexpr int kMaxDegree = 30;
constexpr int kMaxPoints = 1000000;

Status ClumpFromProto(const v1::ClumpParameters& c, const std::string& f, ShapeTemplateOptions* o) {
  if (c.method().empty() || c.method() == "optimized") {
    o->method = FillingMethod::kOptimized;
  } else if (c.method() == "paper") {
    o->method = FillingMethod::kPaper;
  } else {
    return InvalidArgument(f + "method = '" + c.method() + "' is not a filling method (\"optimized\" or \"paper\")");
  }
  const bool paper = o->method == FillingMethod::kPaper;
  auto fraction = [&](double v, const char* name, bool closed, double* out) -> Status {
    if (v == 0.0) return Status::Ok();  // default
    if (!std::isfinite(v) || v < 0.0 || v > 1.0 || (!closed && v == 1.0)) {
      return InvalidArgument(f + name + " = " + NumberText(v) +
                             " is outside the allowed range (0, 1" + (closed ? "]" : ")"));
    }
    *out = v;
    return Status::Ok();
  };
  auto only = [&](bool given, const char* name, const char* method) -> Status {
    if (!given) return Status::Ok();
    return InvalidArgument(f + name + ": applies only to method \"" + method + "\"");
  };
  if (paper) {
    SphereFillingParameters& p = o->filling;
    if (Status s = only(c.protrusion() != 0.0, "protrusion", "optimized"); !s.ok()) return s;
    if (Status s = only(c.target_volume_deviation() != 0.0, "target_volume_deviation", "optimized"); !s.ok()) return s;
    if (Status s = only(c.target_moment_deviation() != 0.0, "target_moment_deviation", "optimized"); !s.ok()) return s;
    if (Status s = only(c.voxels_per_radius() != 0, "voxels_per_radius", "optimized"); !s.ok()) return s;
    if (Status s = fraction(c.d_min(), "d_min", false, &p.d_min); !s.ok()) return s;
    if (Status s = fraction(c.r_min(), "r_min", false, &p.r_min); !s.ok()) return s;
    if (Status s = fraction(c.p_max(), "p_max", true, &p.p_max); !s.ok()) return s;
    if (c.max_spheres() < 0 || c.max_spheres() > 10000) {
      return InvalidArgument(f + "max_spheres = " + std::to_string(c.max_spheres()) +
                             " is outside the allowed range [0, 10000] (0: no cap)");
    }
    p.max_spheres = c.max_spheres();
    if (c.seed() != 0) p.seed = c.seed();
  } else {
    OptimizedFillingParameters& p = o->optimized;
    if (Status s = only(c.d_min() != 0.0, "d_min", "paper"); !s.ok()) return s;
    if (Status s = only(c.p_max() != 0.0, "p_max", "paper"); !s.ok()) return s;
    if (Status s = fraction(c.r_min(), "r_min", false, &p.r_min); !s.ok()) return s;
    if (c.max_spheres() < 0 || c.max_spheres() > 1000) {
      return InvalidArgument(f + "max_spheres = " + std::to_string(c.max_spheres()) +
                             " is outside the allowed range [1, 1000] (0: the default, 30)");
    }
    if (c.max_spheres() != 0) p.max_spheres = c.max_spheres();
    if (!std::isfinite(c.protrusion()) || c.protrusion() < 0.0 || c.protrusion() > 0.5) {
      return InvalidArgument(
          f + "protrusion = " + NumberText(c.protrusion()) +
          " is outside the allowed range [0, 0.5] (× r_eq; 0: the default, 0.10)");
    }
    if (c.protrusion() != 0.0) p.protrusion = c.protrusion();
    auto target = [&](double v, const char* name, double* out) -> Status {
      if (!std::isfinite(v) || v < 0.0 || v >= 1.0) {
        return InvalidArgument(f + name + " = " + NumberText(v) +
                               " is outside the allowed range [0, 1) (0: no target)");
      }
      *out = v;
      return Status::Ok();
    };
    if (Status s = target(c.target_volume_deviation(), "target_volume_deviation", &p.target_volume_deviation); !s.ok()) {
      return s;
    }
    if (Status s = target(c.target_moment_deviation(), "target_moment_deviation", &p.target_moment_deviation); !s.ok()) {
      return s;
    }
    if (c.voxels_per_radius() != 0) {
      if (c.voxels_per_radius() < 6 || c.voxels_per_radius() > 40) {
        return InvalidArgument(f + "voxels_per_radius = " + std::to_string(c.voxels_per_radius()) +
                               " is outside the allowed range [6, 40]");
      }
      p.voxels_per_radius = c.voxels_per_radius();
    }
    if (c.seed() != 0) p.seed = c.seed();
  }
  if (c.mesh_level() != 0) {
    if (c.mesh_level() < 1 || c.mesh_level() > 6) {
      return InvalidArgument(f + "mesh_level = " + std::to_string(c.mesh_level()) +
                             " is outside the allowed range [1, 6]");
    }
    o->mesh_level = c.mesh_level();
  }
  return Status::Ok();
}

}  // namespace

StatusOr<TemplateBuild> TemplateBuildFromProto(const v1::TemplateBuildSpec& spec,
                                               const std::string& field,
                                               const SurfaceLookup& surfaces,
                                               const std::vector<std::string>& default_sources) {
  const std::string f = field + ".";
  TemplateBuild b;
  const std::string& id = spec.template_id();
  if (id.empty() || id.size() > 59 || id[0] < 'a' || id[0] > 'z' ||
      id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos) {
    return InvalidArgument(f + "template_id: '" + id +
                           "' is not a template id: 1-59 characters [a-z0-9-] starting with a letter");
  }
  b.template_id = id;
  if (Status s = ClumpFromProto(spec.clump(), f + "clump.", &b.shape); !s.ok()) return s;
  switch (spec.source_case()) {
    case v1::TemplateBuildSpec::kSphericalHarmonics: {
      const v1::ShCoefficients& sh = spec.spherical_harmonics();
      const std::string g = f + "spherical_harmonics.";
      if (sh.degree() < 0 || sh.degree() > kMaxDegree) {
        return InvalidArgument(g + "degree = " + std::to_string(sh.degree()) +
                               " is outside the allowed range [0, " + std::to_string(kMaxDegree) + "]");
      }
      const int need = sh::CoefficientCount(sh.degree());
      if (sh.coefficients_m_size() != need) {
        return InvalidArgument(g + "coefficients_m: degree " + std::to_string(sh.degree()) +
                               " needs exactly " + std::to_string(need) + " coefficients, got " +
                               std::to_string(sh.coefficients_m_size()));
      }
      Eigen::VectorXd c(need);
      for (int k = 0; k < need; ++k) {
        const double v = sh.coefficients_m(k);
        if (!std::isfinite(v) || std::abs(v) > 1.0) {
          return InvalidArgument(g + "coefficients_m[" + std::to_string(k) + "] = " +
                                 NumberText(v) + " is outside the allowed range [-1, 1] m");
        }
        c[k] = v;
      }
      if (!(c[0] > 0.0)) {
        return InvalidArgument(g + "coefficients_m[0] = " + NumberText(c[0]) +
                               " must be > 0 (it sets the mean radius)");
      }
      StatusOr<ShSurface> surface = ShSurface::Create(sh.degree(), c);
      if (!surface.ok()) return InvalidArgument(g + "coefficients_m: " + surface.status().message());
      b.source = TemplateBuild::Source::kShCoefficients;
      b.surface = std::move(surface.value());
      b.names.push_back("templates/" + id);
      return b;
    }
    case v1::TemplateBuildSpec::kPointCloud: {
      const v1::PointCloud& pc = spec.point_cloud();
      const std::string g = f + "point_cloud.";
      const int degree = pc.degree() == 0 ? sh::kDefaultDegree : pc.degree();
      if (degree < 1 || degree > kMaxDegree) {
        return InvalidArgument(g + "degree = " + std::to_string(pc.degree()) +
                               " is outside the allowed range [1, " + std::to_string(kMaxDegree) +
                               "] (0: 15)");
      }
      const int need = sh::CoefficientCount(degree);
      if (pc.points_m_size() < need || pc.points_m_size() > kMaxPoints) {
        return InvalidArgument(g + "points_m: " + std::to_string(pc.points_m_size()) +
                               " points; degree " + std::to_string(degree) + " needs [" +
                               std::to_string(need) + ", " + std::to_string(kMaxPoints) + "]");
      }
      for (int k = 0; k < pc.points_m_size(); ++k) {
        const v1::Vector3& p = pc.points_m(k);
        const Vec3 v(p.x(), p.y(), p.z());
        if (!v.allFinite() || v.cwiseAbs().maxCoeff() > 1.0) {
          return InvalidArgument(g + "points_m[" + std::to_string(k) +
                                 "]: coordinates must be finite and within [-1, 1] m");
        }
        b.points_m.push_back(v);
      }
      b.source = TemplateBuild::Source::kPointCloud;
      b.fit_degree = degree;
      b.names.push_back("templates/" + id);
      return b;
    }
    case v1::TemplateBuildSpec::kVirtualSand: {
      const v1::VirtualSandSource& vs = spec.virtual_sand();
      const std::string g = f + "virtual_sand.";
      const int count = vs.count() == 0 ? 10 : vs.count();
      if (count < 1 || count > kMaxVirtualSandCount) {
        return InvalidArgument(g + "count = " + std::to_string(vs.count()) +
                               " is outside the allowed range [1, " +
                               std::to_string(kMaxVirtualSandCount) + "] (0: 10)");
      }
      std::vector<std::string> sources(vs.source_templates().begin(), vs.source_templates().end());
      const bool defaults = sources.empty();
      if (defaults) sources = default_sources;
      for (size_t k = 0; k < sources.size(); ++k) {
        StatusOr<ShSurface> s = surfaces ? surfaces(sources[k]) : StatusOr<ShSurface>(NotFound(
                                                                     "no template library"));
        const std::string at =
            defaults ? g + "source_templates (default: the built-in library)"
                     : g + "source_templates[" + std::to_string(k) + "]";
        if (!s.ok()) return Status(s.status().code(), at + ": " + s.status().message());
        b.source_surfaces.push_back(std::move(s.value()));
      }
      if (b.source_surfaces.size() < 2) {
        return InvalidArgument(g + "source_templates: " + std::to_string(b.source_surfaces.size()) +
                               " given; virtual sand needs at least 2 source particles");
      }
      b.source = TemplateBuild::Source::kVirtualSand;
      b.source_templates = std::move(sources);
      b.virtual_sand.count = count;
      if (vs.seed() != 0) b.virtual_sand.seed = vs.seed();
      for (int k = 1; k <= count; ++k) {
        char suffix[8];
        std::snprintf(suffix, sizeof(suffix), "-%03d", k);
        b.names.push_back("templates/" + id + suffix);
      }
      return b;
    }
    case v1::TemplateBuildSpec::SOURCE_NOT_SET: break;
  }
  return InvalidArgument(f + "source: set one of spherical_harmonics, point_cloud or virtual_sand");
}

StatusOr<TemplateJobSummary> RunTemplateJob(const TemplateBuild& build,
                                            const TemplateJobOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto stopped = [&]() -> Status {
    if (options.cancel != nullptr && options.cancel->load()) return {StatusCode::kCancelled, "cancelled"};
    if (options.interrupt != nullptr && options.interrupt->load()) {
      return {StatusCode::kUnavailable, "interrupted by shutdown"};
    }
    return Status::Ok();
  };
  // The surfaces to fill, with what each was made from.
  std::vector<ShSurface> surfaces;
  std::vector<std::string> sources;
  TemplateJobSummary summary;
  switch (build.source) {
    case TemplateBuild::Source::kShCoefficients:
      surfaces.push_back(*build.surface);
      sources.push_back("spherical-harmonic coefficients, degree " +
                        std::to_string(build.surface->degree()));
      break;
    case TemplateBuild::Source::kPointCloud: {
      ShFitOptions fit;
      fit.degree = build.fit_degree;
      StatusOr<ShFitResult> r = FitShSurface(build.points_m, fit);
      if (!r.ok()) {
        return Status(StatusCode::kInvalidArgument,
                      "spec.template_build.point_cloud: " + r.status().message());
      }
      surfaces.push_back(r->surface);
      sources.push_back("point cloud of " + std::to_string(build.points_m.size()) +
                        " points, SH fit degree " + std::to_string(build.fit_degree));
      break;
    }
    case TemplateBuild::Source::kVirtualSand: {
      StatusOr<VirtualSand> sand = GenerateVirtualSand(build.source_surfaces, build.virtual_sand);
      if (!sand.ok()) return sand.status();
      summary.virtual_sand_rejected = sand->rejected;
      std::string from;
      for (const std::string& s : build.source_templates) from += (from.empty() ? "" : ", ") + s;
      for (size_t k = 0; k < sand->particles.size(); ++k) {
        surfaces.push_back(sand->particles[k]);
        sources.push_back("virtual sand particle " + std::to_string(k + 1) + " of " +
                          std::to_string(sand->particles.size()) + ", seed " +
                          std::to_string(build.virtual_sand.seed) + ", from " + from);
      }
      break;
    }
  }
  if (surfaces.size() != build.names.size()) {
    return Internal("template job: " + std::to_string(surfaces.size()) + " surfaces for " +
                    std::to_string(build.names.size()) + " names");
  }
  bool resumable = false;
  if (Status s = ClaimWorkDir(options.work_dir, options.job_name, options.spec_digest, &resumable);
      !s.ok()) {
    return s;
  }
  std::vector<TemplateRecipe> recipes;
  for (size_t k = 0; k < surfaces.size(); ++k) {
    recipes.push_back({std::move(surfaces[k]), build.names[k].substr(10),
                       "created by " + options.job_name + ": " + sources[k]});
  }
  // Stage checkpoints: template k is kept as work_dir/template-(k+1).h5.
  auto stage_file = [&](size_t k) {
    char stage_name[32];
    std::snprintf(stage_name, sizeof(stage_name), "/template-%03zu.h5", k + 1);
    return options.work_dir + stage_name;
  };
  TemplateLibraryBuildOptions lib;
  lib.shape = build.shape;
  lib.stop = stopped;
  lib.resume = [&](size_t k) -> std::optional<ShapeTemplate> {
    std::error_code ec;
    if (!resumable || !std::filesystem::exists(stage_file(k), ec)) return std::nullopt;
    // Built before the restart: the library file holds it bit for bit.
    StatusOr<std::vector<ShapeTemplate>> saved = ReadTemplateLibrary(stage_file(k));
    if (!saved.ok() || saved->size() != 1 || saved->front().name != recipes[k].name) {
      return std::nullopt;
    }
    return std::move(saved->front());
  };
  lib.built = [&](size_t k, const ShapeTemplate& t) -> Status {
    if (options.work_dir.empty()) return Status::Ok();
    const std::string tmp = stage_file(k) + ".tmp";
    std::error_code ec;
    if (Status s = WriteTemplateLibrary(tmp, {t}); !s.ok()) {
      std::filesystem::remove(tmp, ec);
      return s;
    }
    if (Status s = RenameDurably(tmp, stage_file(k)); !s.ok()) {
      std::filesystem::remove(tmp, ec);
      return s;
    }
    return Status::Ok();
  };
  if (options.progress) {
    lib.progress = [&](size_t done, size_t total, const std::string& name) {
      options.progress(static_cast<int>(done), static_cast<int>(total), name);
    };
  }
  StatusOr<TemplateLibraryBuild> written = BuildTemplateLibrary(recipes, options.output_path, lib);
  if (!written.ok()) return written.status();
  summary.templates = std::move(written->templates);
  summary.resumed_templates = static_cast<int>(written->resumed);
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace graindem::jobs
