// Thin helpers over the HDF5 C++ API: attributes, fixed datasets and datasets that grow along
// their first dimension (chunked, unlimited), so long runs stream to disk.
#pragma once

#include <H5Cpp.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/io/file_info.h"

namespace graindem::h5 {

void WriteAttribute(H5::H5Object& obj, const std::string& name, const std::string& value);
void WriteAttribute(H5::H5Object& obj, const std::string& name, double value);
void WriteAttribute(H5::H5Object& obj, const std::string& name, std::int64_t value);

// A dataset of shape [rows, row_shape...] whose rows are appended.
class GrowingDataset {
 public:
  GrowingDataset() = default;
  GrowingDataset(H5::Group& group, const std::string& name, const H5::PredType& type,
                 std::vector<hsize_t> row_shape, const std::string& units);
  void Append(const void* data, hsize_t rows);
  hsize_t rows() const { return rows_; }

 private:
  H5::DataSet dataset_;
  H5::PredType type_ = H5::PredType::NATIVE_DOUBLE;
  std::vector<hsize_t> row_shape_;
  hsize_t rows_ = 0;
};

// Writes a whole dataset of shape `dims` at once.
void WriteDataset(H5::Group& group, const std::string& name, const H5::PredType& type,
                  const std::vector<hsize_t>& dims, const void* data, const std::string& units);

// Whether every group along `path` and the object itself exist (a missing group is no
// exception: the path is walked from the root).
bool PathExists(const H5::H5File& file, const std::string& path);

// Readers used by tests and tools.
std::vector<double> ReadDoubles(const H5::H5File& file, const std::string& path,
                                std::vector<hsize_t>* dims = nullptr);
std::vector<std::int64_t> ReadInt64s(const H5::H5File& file, const std::string& path);
std::string ReadStringAttribute(const H5::H5Object& obj, const std::string& name);
double ReadDoubleAttribute(const H5::H5Object& obj, const std::string& name);
std::int64_t ReadInt64Attribute(const H5::H5Object& obj, const std::string& name);
// A string attribute as the writer meant it: WriteAttribute stores "" as " " (HDF5 has no
// empty fixed-length strings), read back as "".
std::string ReadTextAttribute(const H5::H5Object& obj, const std::string& name);
// Every scalar string, floating-point and integer attribute of `obj`, in the file's order.
FileAttributes ReadScalarAttributes(const H5::H5Object& obj);

}  // namespace graindem::h5
