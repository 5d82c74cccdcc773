// Template library file (HDF5): a set of shape templates, each with its source, SH
// coefficients, generation parameters, member spheres, mass properties of particle and clump,
// deviations and descriptors. Layout: docs/template-library.md.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/shape/shape_template.h"

namespace graindem {

inline constexpr const char* kTemplateLibraryFormat = "graindem.template_library";
// Version 2 added the filling method (optimized | paper) with its parameters and the fidelity
// group (IoU, surface distances, smallest member); version 1 files are still read (method
// paper, fidelity not measured except the smallest member, which follows from the spheres).
inline constexpr std::int64_t kTemplateLibraryVersion = 2;

// Writes (truncating) `path`. Template names must be unique and non-empty and contain no '/'.
Status WriteTemplateLibrary(const std::string& path, const std::vector<ShapeTemplate>& templates);

// Reads every template back, in the order written.
StatusOr<std::vector<ShapeTemplate>> ReadTemplateLibrary(const std::string& path);

// One template to build: the particle's surface, the template's name and what it was made from
// (its `source`).
struct TemplateRecipe {
  ShSurface surface;
  std::string name;
  std::string source;
};

// How BuildTemplateLibrary goes; every hook may be left empty.
struct TemplateLibraryBuildOptions {
  ShapeTemplateOptions shape;
  // Asked before each template and before the library is written; a non-OK status stops the
  // build with it (cancel, shutdown).
  std::function<Status()> stop;
  // A template built before (a checkpoint read back) to use instead of building recipe k.
  std::function<std::optional<ShapeTemplate>(size_t k)> resume;
  // Called with each template built (to checkpoint it); a non-OK status stops the build.
  std::function<Status(size_t k, const ShapeTemplate& built)> built;
  // Called after each template, built or resumed: templates done, of total.
  std::function<void(size_t done, size_t total, const std::string& name)> progress;
  // Set: a recipe that cannot be built is passed here with BuildShapeTemplate's status and left
  // out. Empty: the build stops, FAILED_PRECONDITION (INTERNAL for an internal error) naming the
  // template.
  std::function<void(size_t k, const Status& error)> skip;
};

struct TemplateLibraryBuild {
  std::vector<ShapeTemplate> templates;  // as written, in the recipes' order
  size_t resumed = 0;                    // of them, from `resume`
};

// Builds the templates of `recipes` (BuildShapeTemplate) and writes them as one library to
// `path`, under a temporary name renamed durably when complete (nothing on failure). The one
// path for `graindem templates build` and graindemd's template jobs. FAILED_PRECONDITION when
// no template could be built.
StatusOr<TemplateLibraryBuild> BuildTemplateLibrary(const std::vector<TemplateRecipe>& recipes,
                                                    const std::string& path,
                                                    const TemplateLibraryBuildOptions& options);

}  // namespace graindem
