// Template jobs (JOB_KIND_TEMPLATE, Templates.CreateTemplate): a TemplateBuildSpec — SH
// coefficients, a point cloud (fitted by spherical harmonics), or virtual sand generated from
// existing clump templates — goes through the shape pipeline (engine/shape/shape_template.h:
// mesh → exact mass properties → sphere filling (optimised by default, or the paper's
// Ferellec–McDowell) → clump accuracy) and is
// written as a template library (docs/template-library.md), the job's result file. Installing
// the templates into the server's catalog is the job manager's part.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/shape/shape_template.h"
#include "engine/shape/sh_surface.h"
#include "engine/shape/virtual_sand.h"
#include "graindem/v1/jobs.pb.h"

namespace graindem::jobs {

// The SH surface of a clump template by name ("templates/{id}"); NOT_FOUND / FAILED_PRECONDITION.
using SurfaceLookup = std::function<StatusOr<ShSurface>(const std::string& name)>;

// A validated TemplateBuildSpec: what to build, with every default filled in.
struct TemplateBuild {
  enum class Source { kShCoefficients, kPointCloud, kVirtualSand };
  Source source = Source::kShCoefficients;
  std::string template_id;
  std::optional<ShSurface> surface;  // kShCoefficients
  std::vector<Vec3> points_m;        // kPointCloud
  int fit_degree = 15;               // kPointCloud
  std::vector<std::string> source_templates;  // kVirtualSand
  std::vector<ShSurface> source_surfaces;     // kVirtualSand, same order
  VirtualSandOptions virtual_sand;            // kVirtualSand
  ShapeTemplateOptions shape;
  // The names of the templates the job makes, "templates/{id}" (virtual sand: {id}-001, …).
  std::vector<std::string> names;
};

inline constexpr int kMaxVirtualSandCount = 1000;

// `field` is the spec's path, e.g. "spec.template_build". `default_sources` are the clump
// templates virtual sand uses when the spec names none (the built-in library).
StatusOr<TemplateBuild> TemplateBuildFromProto(const v1::TemplateBuildSpec& spec,
                                               const std::string& field,
                                               const SurfaceLookup& surfaces,
                                               const std::vector<std::string>& default_sources);

struct TemplateJobOptions {
  std::string output_path;  // the library written, atomically (nothing on failure)
  std::string job_name;     // "jobs/{id}", recorded in each template's source
  const std::atomic<bool>* cancel = nullptr;     // → CANCELLED
  const std::atomic<bool>* interrupt = nullptr;  // → UNAVAILABLE (drain; the job runs again)
  // Called after each template: templates done, of total.
  std::function<void(int done, int total, const std::string& name)> progress;
  // Stage checkpoints: each template built is kept here (template-NNN.h5) and, run again after
  // a crash or a drain, read back instead of built again. Claimed for job_name and
  // spec_digest (ClaimWorkDir); empty → none.
  std::string work_dir;
  std::string spec_digest;
};

struct TemplateJobSummary {
  std::vector<ShapeTemplate> templates;  // as written
  double wall_seconds = 0.0;
  int virtual_sand_rejected = 0;  // non-star-shaped draws
  int resumed_templates = 0;      // read back from the work folder instead of built
};

StatusOr<TemplateJobSummary> RunTemplateJob(const TemplateBuild& build,
                                            const TemplateJobOptions& options);

}  // namespace graindem::jobs
