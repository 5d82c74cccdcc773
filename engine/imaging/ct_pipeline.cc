#include "engine/imaging/ct_pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/imaging/filters.h"
#include "engine/shape/sh_fit.h"
#include "engine/shape/sphere_filling.h"

namespace graindem::imaging {
namespace {

class StageClock {
 public:
  explicit StageClock(CtReport& report) : report_(report), start_(std::chrono::steady_clock::now()) {}
  void Done(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    report_.stages.push_back({stage, std::chrono::duration<double>(now - start_).count()});
    start_ = now;
  }

 private:
  CtReport& report_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

Status ValidateCtPipelineOptions(const CtPipelineOptions& o) {
  if (o.median_radius_voxels < 0 || o.median_radius_voxels > 5) {
    return InvalidArgument("median_radius_voxels must be in [0, 5], got " + std::to_string(o.median_radius_voxels));
  }
  if (!(std::isfinite(o.h_maxima_voxels) && o.h_maxima_voxels > 0.0)) {
    return InvalidArgument("h_maxima_voxels must be a positive number of voxels");
  }
  if (o.min_particle_voxels < 1) return InvalidArgument("min_particle_voxels must be at least 1");
  if (o.max_surface_points < 100) return InvalidArgument("max_surface_points must be at least 100");
  if (o.sh_degree < 0 || o.sh_degree > 30) {
    return InvalidArgument("sh_degree must be in [0, 30], got " + std::to_string(o.sh_degree));
  }
  if (o.max_surface_points < (o.sh_degree + 1) * (o.sh_degree + 1)) {
    return InvalidArgument("max_surface_points must be at least (sh_degree + 1)² = " +
                           std::to_string((o.sh_degree + 1) * (o.sh_degree + 1)));
  }
  if (o.build_templates) {
    const Status valid = o.shape.method == FillingMethod::kPaper
                             ? ValidateSphereFillingParameters(o.shape.filling)
                             : ValidateOptimizedFillingParameters(o.shape.optimized);
    if (!valid.ok()) return valid;
  }
  return Status::Ok();
}

std::string DescribeImagingParameters(const CtPipelineOptions& o, std::uint16_t level, double voxel_size_m) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "voxel_size_m=%.6g threshold=%s level=%u median_radius_voxels=%d fill_cavities=%s "
                "split=%s h_maxima_voxels=%.3g min_particle_voxels=%lld remove_border=%s "
                "max_surface_points=%d sh_degree=%d",
                voxel_size_m, o.otsu ? "otsu" : "given", static_cast<unsigned>(level), o.median_radius_voxels,
                o.fill_cavities ? "yes" : "no", o.split_touching ? "watershed" : "none", o.h_maxima_voxels,
                static_cast<long long>(o.min_particle_voxels), o.remove_border_particles ? "yes" : "no",
                o.max_surface_points, o.sh_degree);
  return buf;
}

std::vector<Vec3> ParticleSurfacePoints(const LabelVolume& labels, std::int32_t label, const std::int64_t min[3],
                                        const std::int64_t max[3]) {
  const Grid& g = labels.grid;
  const double s = g.voxel_size_m;
  std::vector<Vec3> points;
  for (std::int64_t z = min[2]; z <= max[2]; ++z) {
    for (std::int64_t y = min[1]; y <= max[1]; ++y) {
      for (std::int64_t x = min[0]; x <= max[0]; ++x) {
        if (labels(x, y, z) != label) continue;
        const Vec3 c = g.Centre(x, y, z);
        const std::int64_t p[3] = {x, y, z};
        const std::int64_t n[3] = {g.nx, g.ny, g.nz};
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = -1; side <= 1; side += 2) {
            std::int64_t q[3] = {p[0], p[1], p[2]};
            q[axis] += side;
            const bool outside = q[axis] < 0 || q[axis] >= n[axis];
            if (!outside && labels(q[0], q[1], q[2]) == label) continue;
            Vec3 f = c;
            f[axis] += 0.5 * side * s;
            points.push_back(f);
          }
        }
      }
    }
  }
  return points;
}

StatusOr<CtPipelineResult> ExtractTemplates(const GreyVolume& volume, const CtPipelineOptions& options,
                                            const CtProgress& progress) {
  if (Status s = ValidateCtPipelineOptions(options); !s.ok()) return s;
  if (volume.grid.size() <= 0 || static_cast<std::int64_t>(volume.data.size()) != volume.grid.size()) {
    return InvalidArgument("empty volume (or its data does not match its dimensions)");
  }
  if (!(volume.grid.voxel_size_m > 0.0)) return InvalidArgument("voxel_size_m must be positive");
  auto report_progress = [&](const std::string& stage, double f) {
    if (progress) progress(stage, f);
  };
  CtPipelineResult result;
  CtReport& report = result.report;
  StageClock clock(report);
  const Grid& g = volume.grid;

  report_progress("median filter", 0.0);
  GreyVolume filtered = MedianFilter(volume, options.median_radius_voxels);
  clock.Done("median filter");

  report_progress("threshold", 0.15);
  if (options.otsu) {
    auto level = OtsuLevel(filtered);
    if (!level.ok()) return level.status();
    report.threshold_level = level.value();
  } else {
    report.threshold_level = options.threshold_level;
  }
  MaskVolume mask = Threshold(filtered, report.threshold_level);
  filtered = GreyVolume();
  clock.Done("threshold");

  if (options.fill_cavities) {
    report.cavity_voxels_filled = FillCavities(mask);
    clock.Done("fill cavities");
  }
  for (const std::uint8_t m : mask.data) report.solid_voxels += m;
  if (report.solid_voxels == 0) {
    return FailedPrecondition("no solid voxel at or above grey level " + std::to_string(report.threshold_level));
  }

  LabelVolume& labels = result.labels;
  int n = 0;
  if (options.split_touching) {
    report_progress("distance transform", 0.3);
    const Volume<std::uint32_t> distance = SquaredDistanceTransform(mask);
    clock.Done("distance transform");
    report_progress("watershed", 0.4);
    n = Watershed(mask, distance, options.h_maxima_voxels, labels);
    clock.Done("watershed");
  } else {
    report_progress("labelling", 0.4);
    n = LabelComponents(mask, Connectivity::kFull26, labels);
    clock.Done("labelling");
  }
  mask = MaskVolume();
  report.found = n;

  report_progress("removal", 0.5);
  std::vector<LabelStatistics> stats = ComputeLabelStatistics(labels, n);
  const RemovalReport removal =
      RemoveBorderAndSmall(labels, stats, options.min_particle_voxels, options.remove_border_particles);
  report.discarded_border = removal.border;
  report.discarded_small = removal.too_small;
  clock.Done("border and size removal");

  const double voxel_volume = g.voxel_size_m * g.voxel_size_m * g.voxel_size_m;
  const std::string parameters = DescribeImagingParameters(options, report.threshold_level, g.voxel_size_m);
  double fit_seconds = 0.0, template_seconds = 0.0;
  for (int l = 1; l <= removal.kept; ++l) {
    report_progress("particles", 0.5 + 0.5 * (l - 1) / removal.kept);
    const LabelStatistics& st = stats[static_cast<std::size_t>(l)];
    CtParticle p;
    p.label = l;
    p.voxels = st.voxels;
    p.voxel_volume_m3 = static_cast<double>(st.voxels) * voxel_volume;
    p.centroid_m = st.centroid;
    auto t0 = std::chrono::steady_clock::now();
    std::vector<Vec3> points = ParticleSurfacePoints(labels, l, st.min, st.max);
    p.surface_points = static_cast<int>(points.size());
    if (static_cast<int>(points.size()) > options.max_surface_points) {
      // Even subsampling: every k-th face centre, k fractional.
      std::vector<Vec3> kept;
      kept.reserve(static_cast<std::size_t>(options.max_surface_points));
      const double step = static_cast<double>(points.size()) / options.max_surface_points;
      for (int k = 0; k < options.max_surface_points; ++k) {
        kept.push_back(points[static_cast<std::size_t>(k * step)]);
      }
      points = std::move(kept);
    }
    ShFitOptions fit_options;
    fit_options.degree = options.sh_degree;
    fit_options.center = st.centroid;
    auto fit = FitShSurface(points, fit_options);
    fit_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char name[64];
    std::snprintf(name, sizeof name, "%s-%04d", options.name_prefix.c_str(), l);
    if (!fit.ok()) {
      p.discarded_because = "SH fit failed: " + fit.status().message();
      ++report.discarded_fit;
      report.particles.push_back(std::move(p));
      continue;
    }
    p.fit_rms_m = fit->rms_residual;
    p.surface = fit->surface;
    if (options.build_templates) {
      t0 = std::chrono::steady_clock::now();
      char where[200];
      std::snprintf(where, sizeof where, " label=%d voxels=%lld centroid_m=(%.6g, %.6g, %.6g) ", l,
                    static_cast<long long>(st.voxels), st.centroid.x(), st.centroid.y(), st.centroid.z());
      const std::string source = "ct:" + (options.scan_name.empty() ? std::string("volume") : options.scan_name) +
                                 where + parameters;
      auto t = BuildShapeTemplate(fit->surface, name, source, options.shape);
      template_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!t.ok()) {
        p.discarded_because = "template failed: " + t.status().message();
        ++report.discarded_fit;
        report.particles.push_back(std::move(p));
        continue;
      }
      result.templates.push_back(std::move(t.value()));
    }
    p.template_name = name;
    report.particles.push_back(std::move(p));
  }
  report.stages.push_back({"surface points and SH fits", fit_seconds});
  if (options.build_templates) report.stages.push_back({"templates (mesh, mass, OMCM)", template_seconds});
  report_progress("done", 1.0);
  if (removal.kept - report.discarded_fit <= 0) {
    return FailedPrecondition("no particle left: " + std::to_string(report.found) + " found, " +
                              std::to_string(report.discarded_border) + " touched the border, " +
                              std::to_string(report.discarded_small) + " below " +
                              std::to_string(options.min_particle_voxels) + " voxels, " +
                              std::to_string(report.discarded_fit) + " failed the SH fit");
  }
  return result;
}

}  // namespace graindem::imaging
