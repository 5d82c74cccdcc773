#include "engine/io/h5.h"

#include <numeric>
#include <sstream>

namespace graindem::h5 {

void WriteAttribute(H5::H5Object& obj, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, value.empty() ? 1 : value.size());
  H5::Attribute a = obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  a.write(type, value.empty() ? std::string(" ") : value);
}

void WriteAttribute(H5::H5Object& obj, const std::string& name, double value) {
  H5::Attribute a = obj.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void WriteAttribute(H5::H5Object& obj, const std::string& name, std::int64_t value) {
  H5::Attribute a = obj.createAttribute(name, H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_INT64, &value);
}

GrowingDataset::GrowingDataset(H5::Group& group, const std::string& name,
                               const H5::PredType& type, std::vector<hsize_t> row_shape,
                               const std::string& units)
    : type_(type), row_shape_(std::move(row_shape)) {
  std::vector<hsize_t> dims{0}, max_dims{H5S_UNLIMITED}, chunk{1};
  const hsize_t row_size = std::accumulate(row_shape_.begin(), row_shape_.end(), hsize_t{1},
                                           std::multiplies<>());
  // Chunks of about 64 KiB.
  chunk[0] = std::max<hsize_t>(1, 8192 / std::max<hsize_t>(1, row_size));
  for (hsize_t d : row_shape_) {
    dims.push_back(d);
    max_dims.push_back(d == 0 ? H5S_UNLIMITED : d);  // a zero chunk or a chunk above a
    chunk.push_back(std::max<hsize_t>(1, d));        // fixed zero size is refused (no walls)
  }
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data(), max_dims.data());
  H5::DSetCreatPropList props;
  props.setChunk(static_cast<int>(chunk.size()), chunk.data());
  dataset_ = group.createDataSet(name, type_, space, props);
  if (!units.empty()) WriteAttribute(dataset_, "units", units);
}

void GrowingDataset::Append(const void* data, hsize_t rows) {
  if (rows == 0) return;
  std::vector<hsize_t> dims{rows_ + rows}, offset{rows_}, count{rows};
  for (hsize_t d : row_shape_) {
    dims.push_back(d);
    offset.push_back(0);
    count.push_back(d);
  }
  dataset_.extend(dims.data());
  H5::DataSpace file_space = dataset_.getSpace();
  file_space.selectHyperslab(H5S_SELECT_SET, count.data(), offset.data());
  H5::DataSpace mem_space(static_cast<int>(count.size()), count.data());
  dataset_.write(data, type_, mem_space, file_space);
  rows_ += rows;
}

void WriteDataset(H5::Group& group, const std::string& name, const H5::PredType& type,
                  const std::vector<hsize_t>& dims, const void* data, const std::string& units) {
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DataSet ds = group.createDataSet(name, type, space);
  const hsize_t n = std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<>());
  if (n > 0) ds.write(data, type);
  if (!units.empty()) WriteAttribute(ds, "units", units);
}

std::vector<double> ReadDoubles(const H5::H5File& file, const std::string& path,
                                std::vector<hsize_t>* dims) {
  H5::DataSet ds = file.openDataSet(path);
  H5::DataSpace space = ds.getSpace();
  std::vector<hsize_t> d(static_cast<size_t>(space.getSimpleExtentNdims()));
  space.getSimpleExtentDims(d.data());
  const hsize_t n = std::accumulate(d.begin(), d.end(), hsize_t{1}, std::multiplies<>());
  std::vector<double> out(n);
  if (n > 0) ds.read(out.data(), H5::PredType::NATIVE_DOUBLE);
  if (dims) *dims = d;
  return out;
}

std::vector<std::int64_t> ReadInt64s(const H5::H5File& file, const std::string& path) {
  H5::DataSet ds = file.openDataSet(path);
  const hsize_t n = static_cast<hsize_t>(ds.getSpace().getSimpleExtentNpoints());
  std::vector<std::int64_t> out(n);
  if (n > 0) ds.read(out.data(), H5::PredType::NATIVE_INT64);
  return out;
}

std::string ReadStringAttribute(const H5::H5Object& obj, const std::string& name) {
  H5::Attribute a = obj.openAttribute(name);
  std::string value;
  a.read(a.getStrType(), value);
  return value;
}

double ReadDoubleAttribute(const H5::H5Object& obj, const std::string& name) {
  double v = 0.0;
  obj.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}

std::int64_t ReadInt64Attribute(const H5::H5Object& obj, const std::string& name) {
  std::int64_t v = 0;
  obj.openAttribute(name).read(H5::PredType::NATIVE_INT64, &v);
  return v;
}

std::string ReadTextAttribute(const H5::H5Object& obj, const std::string& name) {
  std::string v = ReadStringAttribute(obj, name);
  return v == " " ? std::string() : v;
}

FileAttributes ReadScalarAttributes(const H5::H5Object& obj) {
  FileAttributes out;
  for (int k = 0; k < obj.getNumAttrs(); ++k) {
    H5::Attribute a = obj.openAttribute(static_cast<unsigned>(k));
    if (a.getSpace().getSimpleExtentNpoints() != 1) continue;
    const H5T_class_t cls = a.getTypeClass();
    if (cls == H5T_STRING) {
      std::string v;
      a.read(a.getStrType(), v);
      out.push_back({a.getName(), v});
    } else if (cls == H5T_FLOAT) {
      double v = 0.0;
      a.read(H5::PredType::NATIVE_DOUBLE, &v);
      out.push_back({a.getName(), v});
    } else if (cls == H5T_INTEGER) {
      std::int64_t v = 0;
      a.read(H5::PredType::NATIVE_INT64, &v);
      out.push_back({a.getName(), v});
    }
  }
  return out;
}

bool PathExists(const H5::H5File& file, const std::string& path) {
  std::string prefix;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    prefix += "/" + part;
    if (!file.nameExists(prefix)) return false;
  }
  return true;
}

}  // namespace graindem::h5
