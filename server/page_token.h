// AIP-158 page tokens for ListJobs: opaque to clients, they encode the sort key of the last job
// returned (creation time and name), so a page continues right after it even while new jobs
// arrive.
#pragma once

#include <cstdint>
#include <string>

namespace graindem::server {

struct PagePosition {
  std::int64_t create_time_unix_ms = 0;
  std::string name;
};

std::string EncodePageToken(const PagePosition& position);
bool DecodePageToken(const std::string& token, PagePosition* position);

}  // namespace graindem::server
