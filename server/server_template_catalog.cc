#include "server/server_template_catalog.h"

#include <mutex>

namespace graindem::server {

Status ServerTemplateCatalog::AddCreated(const std::string& path) {
  int added = 0;
  return Load({path, Origin::kCreated}, true, &added, nullptr);
}

StatusOr<std::string> ServerTemplateCatalog::RemoveCreated(const std::string& name) {
  std::unique_lock lock(mu_);
  auto it = items_.find(name);
  if (it == items_.end()) return NotFound("name: no template '" + name + "'");
  if (it->second.origin != Origin::kCreated) {
    return FailedPrecondition("name: '" + name + "' belongs to the library '" +
                              it->second.proto.library() +
                              "' of this server; only templates made by CreateTemplate can be "
                              "deleted");
  }
  std::string file = it->second.file;
  items_.erase(it);
  return file;
}

}  // namespace graindem::server
