// SHA-256 of a file (OpenSSL libcrypto), as lowercase hex: the digest ReadResult reports so a
// client can verify a download, resumed or not.
#pragma once

#include <string>

#include "engine/core/status.h"

namespace graindem::server {

StatusOr<std::string> Sha256OfFile(const std::string& path);

}  // namespace graindem::server
