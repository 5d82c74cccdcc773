#include "server/jobs/template_catalog.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <mutex>

#include "engine/io/template_library.h"
#include "server/jobs/template_to_proto.h"

namespace graindem::jobs {

bool IsValidTemplateId(const std::string& id) {
  return !id.empty() && id.size() <= 63 && std::islower(static_cast<unsigned char>(id[0])) != 0 &&
         id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") == std::string::npos;
}

std::string DefaultBuiltinTemplatesDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  for (const char* rel : {"share/graindem/templates", "../share/graindem/templates"}) {
    const std::filesystem::path dir = exe.parent_path() / rel;
    if (std::filesystem::is_directory(dir, ec)) return dir.lexically_normal().string();
  }
  return "";
}

std::vector<std::string> LibraryFilesIn(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".h5") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TemplateCatalog::TemplateCatalog(const std::vector<LibraryFile>& files,
                                 std::vector<std::string>* log) {
  Item sphere;
  sphere.proto = PlainSphereTemplateProto();
  sphere.origin = Origin::kBuiltin;
  items_.emplace(sphere.proto.name(), std::move(sphere));
  for (const LibraryFile& file : files) {
    int added = 0;
    if (Status s = Load(file, false, &added, log); !s.ok()) {
      if (log != nullptr) log->push_back(file.path + ": skipped: " + s.message());
      continue;
    }
    if (log != nullptr) log->push_back(file.path + ": " + std::to_string(added) + " templates");
  }
}

Status TemplateCatalog::Load(const LibraryFile& file, bool all_or_nothing, int* added,
                             std::vector<std::string>* log) {
  StatusOr<std::vector<ShapeTemplate>> read = ReadTemplateLibrary(file.path);
  if (!read.ok()) return read.status();
  Origin origin = file.origin;
  // A created template is one file per template, named after it; anything else placed in the
  // data directory is a server library (not deletable template by template).
  if (origin == Origin::kCreated &&
      (read->size() != 1 ||
       std::filesystem::path(file.path).stem().string() != TemplateIdOf(read->front().name))) {
    origin = Origin::kServerLibrary;
  }
  std::string library = file.path;
  if (origin == Origin::kBuiltin) library = "builtin:" + std::filesystem::path(file.path).filename().string();
  if (origin == Origin::kCreated) library = "created";
  std::unique_lock lock(mu_);
  if (all_or_nothing) {
    for (const ShapeTemplate& e : read.value()) {
      const std::string name = "templates/" + TemplateIdOf(e.name);
      if (items_.count(name) != 0) return AlreadyExists("template '" + name + "' already exists");
    }
  }
  for (const ShapeTemplate& e : read.value()) {
    Item item;
    item.proto = TemplateToProto(e, library);
    item.surface = e.surface;
    item.origin = origin;
    item.file = file.path;
    const std::string name = item.proto.name();
    if (!items_.emplace(name, std::move(item)).second) {
      if (log != nullptr) log->push_back(file.path + ": " + name + " already loaded, skipped");
      continue;
    }
    ++*added;
  }
  return Status::Ok();
}

std::optional<v1::ShapeTemplate> TemplateCatalog::Find(const std::string& name) const {
  std::shared_lock lock(mu_);
  auto it = items_.find(name);
  if (it == items_.end()) return std::nullopt;
  return it->second.proto;
}

StatusOr<ShSurface> TemplateCatalog::Surface(const std::string& name) const {
  std::shared_lock lock(mu_);
  auto it = items_.find(name);
  if (it == items_.end()) return NotFound("no template '" + name + "' on this server");
  if (!it->second.surface) {
    return FailedPrecondition("'" + name + "' has no spherical-harmonic surface (a " +
                              v1::TemplateKind_Name(it->second.proto.kind()) + " template)");
  }
  return *it->second.surface;
}

int TemplateCatalog::size() const {
  std::shared_lock lock(mu_);
  return static_cast<int>(items_.size());
}

std::vector<v1::ShapeTemplate> TemplateCatalog::Page(const std::string& after, int page_size,
                                                     bool full, bool* more) const {
  std::shared_lock lock(mu_);
  std::vector<v1::ShapeTemplate> page;
  auto it = after.empty() ? items_.begin() : items_.upper_bound(after);
  for (; it != items_.end() && static_cast<int>(page.size()) < page_size; ++it) {
    page.push_back(it->second.proto);
    if (!full) page.back().clear_spheres();
  }
  *more = it != items_.end();
  return page;
}

std::vector<std::string> TemplateCatalog::BuiltinClumps() const {
  std::shared_lock lock(mu_);
  std::vector<std::string> names;
  for (const auto& [name, item] : items_) {
    if (item.origin == Origin::kBuiltin && item.surface.has_value()) names.push_back(name);
  }
  return names;
}

}  // namespace graindem::jobs
