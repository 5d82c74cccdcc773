#include "tests/server/hdf5_compare.h"

#include <H5Cpp.h>

#include <cstring>
#include <set>
#include <vector>

namespace graindem::testing {

namespace {

const std::set<std::string> kMachineAttributes = {"wall_time_s", "neighbor_rebuilds", "build_seconds"};

std::vector<char> RawDataset(const H5::DataSet& d, std::vector<hsize_t>& dims) {
  H5::DataSpace space = d.getSpace();
  dims.resize(static_cast<size_t>(space.getSimpleExtentNdims()));
  space.getSimpleExtentDims(dims.data());
  std::vector<char> bytes(static_cast<size_t>(space.getSimpleExtentNpoints()) *
                          d.getDataType().getSize());
  if (!bytes.empty()) d.read(bytes.data(), d.getDataType());
  return bytes;
}

std::vector<char> RawAttribute(const H5::Attribute& a) {
  H5::DataType type = a.getDataType();
  if (type.getClass() == H5T_STRING) {
    std::string s;
    a.read(type, s);
    return {s.begin(), s.end()};
  }
  std::vector<char> bytes(static_cast<size_t>(a.getSpace().getSimpleExtentNpoints()) *
                          type.getSize());
  a.read(type, bytes.data());
  return bytes;
}

std::string CompareAttributes(const H5::H5Object& a, const H5::H5Object& b,
                              const std::string& where) {
  if (a.getNumAttrs() != b.getNumAttrs()) return where + ": attribute count differs";
  for (int k = 0; k < a.getNumAttrs(); ++k) {
    H5::Attribute attr = a.openAttribute(static_cast<unsigned>(k));
    const std::string name = attr.getName();
    if (kMachineAttributes.count(name) != 0) continue;
    if (!b.attrExists(name)) return where + ": attribute " + name + " missing";
    if (RawAttribute(attr) != RawAttribute(b.openAttribute(name))) {
      return where + ": attribute " + name + " differs";
    }
  }
  return {};
}

std::string CompareGroups(const H5::Group& a, const H5::Group& b, const std::string& where) {
  if (std::string d = CompareAttributes(a, b, where); !d.empty()) return d;
  if (a.getNumObjs() != b.getNumObjs()) return where + ": member count differs";
  for (hsize_t k = 0; k < a.getNumObjs(); ++k) {
    const std::string name = a.getObjnameByIdx(k);
    const std::string path = where == "/" ? "/" + name : where + "/" + name;
    if (!b.exists(name)) return path + " missing";
    if (a.getObjTypeByIdx(k) == H5G_GROUP) {
      if (std::string d = CompareGroups(a.openGroup(name), b.openGroup(name), path); !d.empty()) {
        return d;
      }
      continue;
    }
    H5::DataSet da = a.openDataSet(name), db = b.openDataSet(name);
    std::vector<hsize_t> dims_a, dims_b;
    const std::vector<char> va = RawDataset(da, dims_a), vb = RawDataset(db, dims_b);
    if (dims_a != dims_b) return path + ": shape differs";
    if (va != vb) return path + ": values differ";
    if (std::string d = CompareAttributes(da, db, path); !d.empty()) return d;
  }
  return {};
}

}  // namespace

std::string CompareResultFiles(const std::string& a, const std::string& b) {
  try {
    H5::Exception::dontPrint();
    H5::H5File fa(a, H5F_ACC_RDONLY), fb(b, H5F_ACC_RDONLY);
    return CompareGroups(fa.openGroup("/"), fb.openGroup("/"), "/");
  } catch (const H5::Exception& e) {
    return "HDF5 error: " + e.getDetailMsg();
  }
}

}  // namespace graindem::testing
