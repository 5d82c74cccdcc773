#include "server/jobs/result_segments.h"

#include <H5Cpp.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "engine/io/h5.h"
#include "engine/io/xdmf.h"
#include "engine/io/durable_file.h"

namespace graindem::jobs {

namespace {

const char* const kGrowingGroups[] = {"/timeseries", "/trajectory", "/contacts"};
const char* const kFrameOffset = "/contacts/frame_offset";

struct Rows {
  std::vector<hsize_t> dims;  // [rows, row_shape...]
  std::vector<double> doubles;
  std::vector<std::int64_t> ints;
  bool is_integer = false;
};

Rows ReadAll(H5::DataSet& dataset) {
  Rows r;
  H5::DataSpace space = dataset.getSpace();
  r.dims.resize(static_cast<size_t>(space.getSimpleExtentNdims()));
  space.getSimpleExtentDims(r.dims.data());
  hsize_t n = 1;
  for (hsize_t d : r.dims) n *= d;
  r.is_integer = dataset.getTypeClass() == H5T_INTEGER;
  if (n == 0) return r;
  if (r.is_integer) {
    r.ints.resize(n);
    dataset.read(r.ints.data(), H5::PredType::NATIVE_INT64);
  } else {
    r.doubles.resize(n);
    dataset.read(r.doubles.data(), H5::PredType::NATIVE_DOUBLE);
  }
  return r;
}

void AppendRows(H5::DataSet& base, const Rows& rows, hsize_t from_row) {
  if (rows.dims.empty() || rows.dims[0] <= from_row) return;
  H5::DataSpace base_space = base.getSpace();
  std::vector<hsize_t> dims(static_cast<size_t>(base_space.getSimpleExtentNdims()));
  base_space.getSimpleExtentDims(dims.data());
  const hsize_t added = rows.dims[0] - from_row;
  hsize_t row_size = 1;
  for (size_t k = 1; k < rows.dims.size(); ++k) row_size *= rows.dims[k];
  std::vector<hsize_t> offset(dims.size(), 0), count = rows.dims;
  offset[0] = dims[0];
  count[0] = added;
  dims[0] += added;
  base.extend(dims.data());
  H5::DataSpace file_space = base.getSpace();
  file_space.selectHyperslab(H5S_SELECT_SET, count.data(), offset.data());
  H5::DataSpace mem_space(static_cast<int>(count.size()), count.data());
  if (rows.is_integer) {
    base.write(rows.ints.data() + from_row * row_size, H5::PredType::NATIVE_INT64, mem_space,
               file_space);
  } else {
    base.write(rows.doubles.data() + from_row * row_size, H5::PredType::NATIVE_DOUBLE, mem_space,
               file_space);
  }
}

void ReplaceAttribute(H5::Group& root, const char* name, double value) {
  if (root.attrExists(name)) root.removeAttr(name);
  h5::WriteAttribute(root, name, value);
}
void ReplaceAttribute(H5::Group& root, const char* name, std::int64_t value) {
  if (root.attrExists(name)) root.removeAttr(name);
  h5::WriteAttribute(root, name, value);
}

}  // namespace

Status MergeResultSegments(const std::vector<std::string>& segments, const std::string& output) {
  if (segments.empty()) return Internal("result: no segments to merge");
  const std::string tmp = output + ".tmp";
  std::error_code ec;
  std::filesystem::copy_file(segments.front(), tmp,
                             std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);  // nothing half-written stays behind
    return Internal("result: cannot copy '" + segments.front() + "': " + why);
  }
  H5::Exception::dontPrint();
  try {
    H5::H5File base(tmp, H5F_ACC_RDWR);
    H5::Group root = base.openGroup("/");
    double wall_seconds = h5::ReadDoubleAttribute(root, "wall_time_s");
    std::int64_t rebuilds = h5::ReadInt64Attribute(root, "neighbor_rebuilds");
    std::int64_t steps = h5::ReadInt64Attribute(root, "steps");
    double simulated = h5::ReadDoubleAttribute(root, "simulated_time_s");
    for (size_t k = 1; k < segments.size(); ++k) {
      H5::H5File part(segments[k], H5F_ACC_RDONLY);
      H5::Group part_root = part.openGroup("/");
      for (const char* group_name : kGrowingGroups) {
        H5::Group group = base.openGroup(group_name);
        const hsize_t n = group.getNumObjs();
        for (hsize_t i = 0; i < n; ++i) {
          const std::string name = group.getObjnameByIdx(i);
          const std::string path = std::string(group_name) + "/" + name;
          H5::DataSet target = base.openDataSet(path);
          H5::DataSet source = part.openDataSet(path);
          Rows rows = ReadAll(source);
          if (path == kFrameOffset) {
            // Each segment's offsets start at 0 for its own contact rows; shift them past
            // the rows already in the base and drop the leading 0.
            Rows have = ReadAll(target);
            const std::int64_t shift = have.ints.empty() ? 0 : have.ints.back();
            for (std::int64_t& v : rows.ints) v += shift;
            AppendRows(target, rows, have.ints.empty() ? 0 : 1);
          } else {
            AppendRows(target, rows, 0);
          }
        }
      }
      wall_seconds += h5::ReadDoubleAttribute(part_root, "wall_time_s");
      rebuilds += h5::ReadInt64Attribute(part_root, "neighbor_rebuilds");
      steps = h5::ReadInt64Attribute(part_root, "steps");
      simulated = h5::ReadDoubleAttribute(part_root, "simulated_time_s");
    }
    ReplaceAttribute(root, "steps", steps);
    ReplaceAttribute(root, "simulated_time_s", simulated);
    ReplaceAttribute(root, "wall_time_s", wall_seconds);
    ReplaceAttribute(root, "neighbor_rebuilds", rebuilds);
    base.close();
  } catch (const H5::Exception& e) {
    std::filesystem::remove(tmp, ec);
    return Internal("result: merging segments: HDF5 error: " + e.getDetailMsg());
  }
  if (Status s = RenameDurably(tmp, output); !s.ok()) {
    std::filesystem::remove(tmp, ec);
    return s;
  }
  return WriteXdmfSidecar(output);  // the ParaView sidecar of the merged file
}

}  // namespace graindem::jobs
