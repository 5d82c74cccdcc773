// What every graindem HDF5 file carries at its root: the "format" attribute that names its kind
// (graindem.run, graindem.direct_shear, …) and scalar attributes that record its parameters.
// The typed readers beside each writer (run_file.h, shear_result.h, template_library.h) read
// the contents; these two read what a listing of any of them needs.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "engine/core/status.h"

namespace graindem {

// One scalar attribute as stored: its name (with the unit in it, e.g. "time_step_s") and value.
struct FileAttribute {
  std::string name;
  std::variant<std::int64_t, double, std::string> value;
};

// The scalar attributes of one group, in the order the file lists them; array attributes and
// other types are left out. For tables of "every parameter the file records".
using FileAttributes = std::vector<FileAttribute>;

// The root's "format" attribute, "" when the file has none. NotFound when there is no file,
// InvalidArgument when it is not an HDF5 file.
StatusOr<std::string> ReadFileFormat(const std::string& path);

}  // namespace graindem
