// The template catalog a job spec names its templates in: the built-in plain sphere, the library
// the server ships (made from the bundled NIST sand at build time,
// share/graindem/templates/*.h5), the library files given with --templates, and on the server
// `<data-dir>/templates/*.h5` — among them one file per template made by CreateTemplate
// ("created", the only deletable ones). It lives beside the job mappings because graindemd and
// `graindem run --local` look templates up through it alike. This class only reads; the
// server's catalog (server/server_template_catalog.h) adds and removes the created templates
// while the Templates service reads, so the items are guarded here and readers get copies (a
// template deleted meanwhile never dangles).
#pragma once

#include <map>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/shape/sh_surface.h"
#include "graindem/v1/templates.pb.h"

namespace graindem::jobs {

// Template ids: [a-z0-9-], 1–63 characters starting with a letter (the job-id rule), so names
// are safe in paths and URLs.
bool IsValidTemplateId(const std::string& id);

// The folder of the built-in libraries: share/graindem/templates next to the executable (a
// build tree) or in ../share (an installed bin/); empty when neither exists.
std::string DefaultBuiltinTemplatesDir();
// The *.h5 files of a folder, sorted; none when it does not exist.
std::vector<std::string> LibraryFilesIn(const std::string& dir);

class TemplateCatalog {
 public:
  enum class Origin { kBuiltin, kServerLibrary, kCreated };
  struct LibraryFile {
    std::string path;
    Origin origin = Origin::kServerLibrary;
  };

  // `log` receives one line per library read or skipped. A file that holds exactly one
  // template under `created_dir` whose file name is its id is a created template.
  TemplateCatalog(const std::vector<LibraryFile>& files, std::vector<std::string>* log);

  std::optional<v1::ShapeTemplate> Find(const std::string& name) const;
  // The SH surface a clump template was built from (for virtual sand), in metres. NOT_FOUND
  // for an unknown name, FAILED_PRECONDITION for a template without one (the plain sphere).
  StatusOr<ShSurface> Surface(const std::string& name) const;
  int size() const;
  // Up to `page_size` templates after `after` (name order), without member spheres unless
  // `full`; `more` tells whether any follow.
  std::vector<v1::ShapeTemplate> Page(const std::string& after, int page_size, bool full,
                                      bool* more) const;
  // Names of the clump templates of the built-in library.
  std::vector<std::string> BuiltinClumps() const;

 protected:
  // For the server's catalog, which adds created templates (server/server_template_catalog.h).
  struct Item {
    v1::ShapeTemplate proto;
    std::optional<ShSurface> surface;
    Origin origin = Origin::kServerLibrary;
    std::string file;
  };
  // Adds the templates of `file`; with `all_or_nothing`, ALREADY_EXISTS and nothing added when
  // a name is taken (else such a name is skipped, with a line in `log`).
  Status Load(const LibraryFile& file, bool all_or_nothing, int* added,
              std::vector<std::string>* log);

  mutable std::shared_mutex mu_;
  std::map<std::string, Item> items_;  // by name
};

}  // namespace graindem::jobs
