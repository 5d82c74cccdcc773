#include "server/page_token.h"

#include <charconv>

namespace graindem::server {

namespace {
constexpr char kHex[] = "0123456789abcdef";
}

std::string EncodePageToken(const PagePosition& p) {
  const std::string plain = "v1|" + std::to_string(p.create_time_unix_ms) + "|" + p.name;
  std::string hex;
  for (unsigned char c : plain) {
    hex += kHex[c >> 4];
    hex += kHex[c & 15];
  }
  return hex;
}

bool DecodePageToken(const std::string& token, PagePosition* p) {
  if (token.size() % 2 != 0 || token.size() > 512) return false;
  std::string plain;
  for (size_t k = 0; k < token.size(); k += 2) {
    int v = 0;
    const auto r = std::from_chars(token.data() + k, token.data() + k + 2, v, 16);
    if (r.ec != std::errc() || r.ptr != token.data() + k + 2) return false;
    plain += static_cast<char>(v);
  }
  if (plain.rfind("v1|", 0) != 0) return false;
  const size_t bar = plain.find('|', 3);
  if (bar == std::string::npos) return false;
  const auto r = std::from_chars(plain.data() + 3, plain.data() + bar, p->create_time_unix_ms);
  if (r.ec != std::errc() || r.ptr != plain.data() + bar) return false;
  p->name = plain.substr(bar + 1);
  return true;
}

}  // namespace graindem::server
