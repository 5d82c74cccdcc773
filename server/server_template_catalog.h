// The server's template catalog: the catalog jobs look templates up in (server/jobs/
// template_catalog.h), plus the templates CreateTemplate makes. Template jobs add them
// (JobManager::InstallTemplates) while the Templates service reads, and DeleteTemplate removes
// them; only created templates can be removed. `graindem run --local` uses the read-only
// catalog.
#pragma once

#include <string>

#include "engine/core/status.h"
#include "server/jobs/template_catalog.h"

namespace graindem::server {

class ServerTemplateCatalog : public jobs::TemplateCatalog {
 public:
  using jobs::TemplateCatalog::TemplateCatalog;

  // Adds every template of the library file `path` as "created". ALREADY_EXISTS (nothing added)
  // when a name is taken.
  Status AddCreated(const std::string& path);
  // Removes a created template and returns the library file it came from, for the caller to
  // delete. NOT_FOUND / FAILED_PRECONDITION (built-in or server library).
  StatusOr<std::string> RemoveCreated(const std::string& name);
};

}  // namespace graindem::server
