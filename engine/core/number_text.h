// Numbers as text, one spelling for each use: messages, and data that must read back exactly.
#pragma once

#include <cstdio>
#include <string>

namespace graindem {

// Six significant digits, as printf's %g and an ostream's default ("0.001", "2e+09"): the
// numbers of error messages and descriptions.
inline std::string NumberText(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// Every digit a double needs to read back to the same value (%.17g): data files, metrics.
inline std::string ExactNumberText(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace graindem
