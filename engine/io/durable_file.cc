#include "engine/io/durable_file.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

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

namespace {

std::string ParentOf(const std::string& path) {
  const std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return FileError("cannot create '" + tmp + "'");
  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      Status why = FileError("cannot write '" + tmp + "'");
      ::close(fd);
      ::unlink(tmp.c_str());
      return why;
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    Status why = FileError("cannot sync '" + tmp + "'");
    ::close(fd);
    ::unlink(tmp.c_str());
    return why;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    Status why = FileError("cannot rename '" + tmp + "' to '" + path + "'");
    ::unlink(tmp.c_str());
    return why;
  }
  return SyncPath(ParentOf(path));
}

bool DiskNearlyFull(const std::string& path, std::uint64_t min_free_bytes) {
  std::filesystem::path p(path);
  std::error_code ec;
  while (!p.empty() && !std::filesystem::exists(p, ec)) p = p.parent_path();
  struct statvfs v {};
  if (::statvfs(p.empty() ? "." : p.c_str(), &v) != 0) return false;
  return static_cast<std::uint64_t>(v.f_bavail) * v.f_frsize < min_free_bytes;
}

StatusOr<std::string> ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open '" + path + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Internal("cannot read '" + path + "'");
  return buffer.str();
}

}  // namespace graindem
