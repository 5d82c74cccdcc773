#include "engine/io/durable_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace graindem {

Status FileError(const std::string& what) {
  const int e = errno;
  const std::string text = what + ": " + std::strerror(e);
  if (e == ENOSPC || e == EDQUOT) return {StatusCode::kResourceExhausted, text};
  return Internal(text);
}

Status SyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return FileError("cannot open '" + path + "' to sync");
  if (::fsync(fd) != 0) {
    Status s = FileError("cannot sync '" + path + "'");
    ::close(fd);
    return s;
  }
  ::close(fd);
  return Status::Ok();
}

Status RenameDurably(const std::string& from, const std::string& to) {
  if (Status s = SyncPath(from); !s.ok()) return s;
  if (::rename(from.c_str(), to.c_str()) != 0) {
    return FileError("cannot rename '" + from + "' to '" + to + "'");
  }
  const std::filesystem::path p(to);
  return SyncPath(p.has_parent_path() ? p.parent_path().string() : std::string("."));
}

}  // namespace graindem
