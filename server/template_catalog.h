// The server's template library, read once at start: the built-in plain sphere plus every
// template of the library files given (made by `graindem templates build`, e.g. from the
// bundled NIST sand in data/nist-sand-sh) and of `<data-dir>/templates/*.h5`. Read-only after
// construction, so the Templates service reads it without locks.
#pragma once

#include <string>
#include <vector>

#include "graindem/v1/templates.pb.h"

namespace graindem::server {

class TemplateCatalog {
 public:
  // `log` receives one line per library read or skipped.
  TemplateCatalog(const std::vector<std::string>& library_files, std::vector<std::string>* log);

  // In name order.
  const std::vector<v1::ShapeTemplate>& templates() const { return templates_; }
  const v1::ShapeTemplate* Find(const std::string& name) const;

 private:
  std::vector<v1::ShapeTemplate> templates_;
};

}  // namespace graindem::server
