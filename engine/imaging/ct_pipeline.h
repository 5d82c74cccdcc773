// µCT volume → separated, labelled particles → surface vertices → SH surfaces → shape
// templates (paper §2.1–2.2). Stages, in order:
//   1. median filter of the grey values (radius in voxels, box neighbourhood);
//   2. threshold: a given grey level or Otsu's;
//   3. fill pores enclosed in a grain (a star-shaped SH surface has none);
//   4. exact Euclidean distance transform of the solid;
//   5. marker-controlled watershed with h-maxima markers (splits touching grains; h guards
//      against over-segmentation) — or, with split_touching off, 26-connected components;
//   6. removal of particles touching the volume border and of particles below a voxel count;
//   7. per particle: the faces between its voxels and any other voxel → face centres (the
//      boundary of the voxel set, in metres) → least-squares SH fit about the voxel centroid;
//   8. shape template (mesh, exact mass properties, OMCM clump, accuracy, descriptors) whose
//      `source` records the scan and every imaging parameter.
// The one entry point for callers (CLI, server jobs) is ExtractTemplates.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/imaging/volume.h"
#include "engine/shape/shape_template.h"

namespace graindem::imaging {

struct CtPipelineOptions {
  int median_radius_voxels = 1;   // 0: no median filter
  bool otsu = true;               // false: use threshold_level
  std::uint16_t threshold_level = 0;  // grey value; solid where v ≥ level
  bool fill_cavities = true;
  bool split_touching = true;
  // Smallest dynamic of a distance-map maximum that makes it a separate particle [voxels].
  double h_maxima_voxels = 3.0;
  std::int64_t min_particle_voxels = 500;  // smaller particles are discarded
  bool remove_border_particles = true;
  int max_surface_points = 6000;  // face centres used by one fit (evenly subsampled)
  int sh_degree = 15;
  bool build_templates = true;  // false: stop after the SH fits (no clumps)
  ShapeTemplateOptions shape;
  std::string name_prefix = "ct";
  std::string scan_name;  // recorded in each template's source (e.g. the file name)
};

// Refuses options out of range, naming the field and the allowed range.
Status ValidateCtPipelineOptions(const CtPipelineOptions& options);

struct CtParticle {
  int label = 0;                   // in the final label volume
  std::int64_t voxels = 0;
  double voxel_volume_m3 = 0.0;    // voxels × voxel volume [m³]
  Vec3 centroid_m = Vec3::Zero();  // of the voxel centres, scan frame [m]
  int surface_points = 0;          // face centres found (before subsampling)
  double fit_rms_m = 0.0;          // RMS radial residual of the SH fit [m]
  ShSurface surface;               // about centroid_m [m]
  std::string template_name;       // empty if it was discarded
  std::string discarded_because;   // empty if kept
};

struct CtStageTime {
  std::string stage;
  double seconds = 0.0;
};

struct CtReport {
  std::uint16_t threshold_level = 0;
  std::int64_t solid_voxels = 0;
  std::int64_t cavity_voxels_filled = 0;
  int found = 0;              // particles after splitting, before any removal
  int discarded_border = 0;   // touched a face of the volume
  int discarded_small = 0;    // below min_particle_voxels
  int discarded_fit = 0;      // SH fit or template failed (reason in the particle)
  std::vector<CtParticle> particles;  // every particle that passed the border/size removal
  std::vector<CtStageTime> stages;
};

struct CtPipelineResult {
  std::vector<ShapeTemplate> templates;
  CtReport report;
  LabelVolume labels;  // final labels (kept particles 1…n, CtParticle::label)
};

// stage name and progress of the whole run in [0, 1].
using CtProgress = std::function<void(const std::string& stage, double fraction)>;

// The engine-level entry point: volume + options → templates + report. Errors: InvalidArgument
// for bad options, FailedPrecondition when the volume holds no particle (a single grey value,
// or nothing solid above the threshold, or every particle discarded).
StatusOr<CtPipelineResult> ExtractTemplates(const GreyVolume& volume, const CtPipelineOptions& options,
                                            const CtProgress& progress = {});

// Stage 7 on its own: the centres of the faces between voxels of `label` and voxels of any
// other value (or the outside), in the scan frame [m], within the inclusive voxel box.
std::vector<Vec3> ParticleSurfacePoints(const LabelVolume& labels, std::int32_t label, const std::int64_t min[3],
                                        const std::int64_t max[3]);

// A one-line record of the imaging parameters (stored as each template's source).
std::string DescribeImagingParameters(const CtPipelineOptions& options, std::uint16_t level, double voxel_size_m);

}  // namespace graindem::imaging
