#include "server/store/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace graindem::store {

namespace {

std::string ErrnoText() { return std::strerror(errno); }

std::string ParentOf(const std::string& path) {
  const std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

}  // namespace

Status SyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Internal("cannot open '" + path + "' to sync: " + ErrnoText());
  const int rc = ::fsync(fd);
  const std::string why = rc != 0 ? ErrnoText() : std::string();
  ::close(fd);
  if (rc != 0) return Internal("cannot sync '" + path + "': " + why);
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Internal("cannot create '" + tmp + "': " + ErrnoText());
  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = ErrnoText();
      ::close(fd);
      ::unlink(tmp.c_str());
      return Internal("cannot write '" + tmp + "': " + why);
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string why = ErrnoText();
    ::close(fd);
    ::unlink(tmp.c_str());
    return Internal("cannot sync '" + tmp + "': " + why);
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = ErrnoText();
    ::unlink(tmp.c_str());
    return Internal("cannot rename '" + tmp + "' to '" + path + "': " + why);
  }
  return SyncPath(ParentOf(path));
}

Status RenameDurably(const std::string& from, const std::string& to) {
  if (Status s = SyncPath(from); !s.ok()) return s;
  if (::rename(from.c_str(), to.c_str()) != 0) {
    return Internal("cannot rename '" + from + "' to '" + to + "': " + ErrnoText());
  }
  return SyncPath(ParentOf(to));
}

StatusOr<std::string> ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open '" + path + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Internal("cannot read '" + path + "'");
  return buffer.str();
}

}  // namespace graindem::store
