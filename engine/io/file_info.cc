#include "engine/io/file_info.h"

#include <filesystem>
#include <system_error>

#include "engine/io/h5.h"

namespace graindem {

StatusOr<std::string> ReadFileFormat(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return NotFound("file '" + path + "' does not exist");
  }
  H5::Exception::dontPrint();
  try {
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    return root.attrExists("format") ? h5::ReadStringAttribute(root, "format") : std::string();
  } catch (const H5::Exception& e) {
    return InvalidArgument("file '" + path + "': HDF5 error: " + e.getDetailMsg());
  }
}

}  // namespace graindem
