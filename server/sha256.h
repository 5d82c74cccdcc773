// SHA-256 of a file (OpenSSL libcrypto), as lowercase hex: the digest ReadResult reports so a
// client can verify a download, resumed or not.
#pragma once

#include <string>

#include "engine/core/status.h"

namespace graindem::server {

StatusOr<std::string> Sha256OfFile(const std::string& path);
// SHA-256 of bytes in memory, as lowercase hex.
std::string Sha256Hex(const std::string& bytes);

}  // namespace graindem::server
