// Small helpers for the benches' hand-rolled flag parsers.
#pragma once

#include <cstdlib>
#include <vector>

namespace graindem::bench {

// "25,50,75" → {25, 50, 75}; stops at the first entry that is not a number.
inline std::vector<double> ParseDoubleList(const char* text) {
  std::vector<double> values;
  for (const char* p = text; *p != '\0';) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) break;
    values.push_back(v);
    p = *end == ',' ? end + 1 : end;
  }
  return values;
}

}  // namespace graindem::bench
