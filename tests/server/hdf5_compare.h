// Compares two graindem result files dataset by dataset (every value bit for bit) and attribute
// by attribute, except the attributes that describe the machine rather than the physics: the
// wall-clock times (wall_time_s, a template's build_seconds) and the neighbour-list rebuild
// count (a resumed run rebuilds its list once more at the restart; results do not depend on
// when the list is rebuilt).
#pragma once

#include <string>

namespace graindem::testing {

// Empty when equal; otherwise the first difference.
std::string CompareResultFiles(const std::string& a, const std::string& b);

}  // namespace graindem::testing
