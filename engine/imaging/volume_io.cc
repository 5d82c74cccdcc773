#include "engine/imaging/volume_io.h"

#include <H5Cpp.h>
#include <tiffio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/io/h5.h"

namespace graindem::imaging {
namespace {

namespace fs = std::filesystem;

Status DataLoss(std::string message) { return {StatusCode::kDataLoss, std::move(message)}; }

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsTiffName(const fs::path& p) {
  const std::string e = Lower(p.extension().string());
  return e == ".tif" || e == ".tiff";
}

Status CheckDimensions(std::int64_t nx, std::int64_t ny, std::int64_t nz, const VolumeReadOptions& o,
                       const std::string& what) {
  if (nx <= 0 || ny <= 0 || nz <= 0) {
    return InvalidArgument(what + ": empty volume (" + std::to_string(nx) + " x " + std::to_string(ny) +
                           " x " + std::to_string(nz) + " voxels)");
  }
  const double voxels = static_cast<double>(nx) * static_cast<double>(ny) * static_cast<double>(nz);
  if (voxels > static_cast<double>(o.max_voxels)) {
    return InvalidArgument(what + ": volume of " + std::to_string(nx) + " x " + std::to_string(ny) + " x " +
                           std::to_string(nz) + " voxels is above the limit of " +
                           std::to_string(o.max_voxels) + " voxels (max_voxels)");
  }
  return Status::Ok();
}

// Combines the voxel size of the file (0 if none) with the one given by the caller.
StatusOr<double> ResolveVoxelSize(double from_file, const VolumeReadOptions& o, const std::string& what) {
  if (from_file != 0.0 && !(std::isfinite(from_file) && from_file > 0.0)) {
    return InvalidArgument(what + ": voxel_size_m in the file must be a positive number of metres");
  }
  if (o.voxel_size_m != 0.0 && !(std::isfinite(o.voxel_size_m) && o.voxel_size_m > 0.0)) {
    return InvalidArgument("voxel_size_m must be a positive number of metres");
  }
  if (from_file > 0.0 && o.voxel_size_m > 0.0 &&
      std::abs(from_file - o.voxel_size_m) > 1e-6 * from_file) {
    char buf[200];
    std::snprintf(buf, sizeof buf, ": the file says voxel_size_m = %.6g m but %.6g m was given", from_file,
                  o.voxel_size_m);
    return InvalidArgument(what + buf);
  }
  const double s = from_file > 0.0 ? from_file : o.voxel_size_m;
  if (s <= 0.0) return InvalidArgument(what + ": no voxel size: give voxel_size_m (--voxel-size, metres)");
  return s;
}

// ---------------------------------------------------------------------------------------- TIFF

thread_local std::string tiff_error;

void TiffErrorHandler(const char* module, const char* fmt, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  tiff_error = (module ? std::string(module) + ": " : std::string()) + buf;
}

struct TiffCloser {
  void operator()(TIFF* t) const {
    if (t) TIFFClose(t);
  }
};
using TiffPtr = std::unique_ptr<TIFF, TiffCloser>;

void InstallTiffHandlers() {
  TIFFSetErrorHandler(TiffErrorHandler);
  TIFFSetWarningHandler(nullptr);
}

struct PageInfo {
  std::uint32_t width = 0, height = 0;
  int bits = 0;
};

StatusOr<PageInfo> ReadPageInfo(TIFF* tif, const std::string& where) {
  PageInfo p;
  std::uint16_t bits = 0, samples = 1, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
  TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &p.width);
  TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &p.height);
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
  if (samples != 1) {
    return InvalidArgument(where + ": unsupported pixel type: " + std::to_string(samples) +
                           " samples per pixel (only single-channel greyscale is supported)");
  }
  const char* fmt = format == SAMPLEFORMAT_UINT ? "unsigned" : format == SAMPLEFORMAT_INT ? "signed"
                    : format == SAMPLEFORMAT_IEEEFP                                    ? "float"
                                                                                       : "other";
  if (format != SAMPLEFORMAT_UINT || (bits != 8 && bits != 16)) {
    return InvalidArgument(where + ": unsupported pixel type: " + std::to_string(bits) + "-bit " + fmt +
                           " (supported: 8- or 16-bit unsigned)");
  }
  p.bits = bits;
  return p;
}

// Reads one page into slice z of `v` (already sized).
Status ReadPage(TIFF* tif, const PageInfo& p, GreyVolume& v, std::int64_t z, const std::string& where) {
  const std::size_t bytes = static_cast<std::size_t>(p.bits / 8);
  const std::int64_t nx = v.grid.nx;
  auto store = [&](const unsigned char* src, std::int64_t x0, std::int64_t y, std::int64_t count) {
    for (std::int64_t i = 0; i < count; ++i) {
      std::uint16_t value = 0;
      if (bytes == 1) {
        value = src[i];
      } else {
        std::memcpy(&value, src + 2 * i, 2);
      }
      v(x0 + i, y, z) = value;
    }
  };
  if (TIFFIsTiled(tif)) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(tif, TIFFTAG_TILELENGTH, &th);
    std::vector<unsigned char> tile(static_cast<std::size_t>(TIFFTileSize(tif)));
    for (std::uint32_t y0 = 0; y0 < p.height; y0 += th) {
      for (std::uint32_t x0 = 0; x0 < p.width; x0 += tw) {
        tiff_error.clear();
        if (TIFFReadTile(tif, tile.data(), x0, y0, 0, 0) < 0) {
          return DataLoss(where + ": truncated or corrupt TIFF tile at (" + std::to_string(x0) + ", " +
                          std::to_string(y0) + "): " + tiff_error);
        }
        const std::int64_t w = std::min<std::int64_t>(tw, nx - x0);
        for (std::uint32_t dy = 0; dy < th && y0 + dy < p.height; ++dy) {
          store(tile.data() + static_cast<std::size_t>(dy) * tw * bytes, x0, y0 + dy, w);
        }
      }
    }
    return Status::Ok();
  }
  std::vector<unsigned char> row(static_cast<std::size_t>(TIFFScanlineSize(tif)));
  if (row.size() < static_cast<std::size_t>(nx) * bytes) return DataLoss(where + ": scanline too short");
  for (std::uint32_t y = 0; y < p.height; ++y) {
    tiff_error.clear();
    if (TIFFReadScanline(tif, row.data(), y, 0) < 0) {
      return DataLoss(where + ": truncated or corrupt TIFF at row " + std::to_string(y) + ": " + tiff_error);
    }
    store(row.data(), 0, y, nx);
  }
  return Status::Ok();
}

struct TiffFile {
  fs::path path;
  TiffPtr tif;
  int pages = 0;
};

StatusOr<ScanVolume> ReadTiff(const std::vector<fs::path>& files, bool folder, const std::string& what,
                              const VolumeReadOptions& o) {
  InstallTiffHandlers();
  std::vector<TiffFile> opened;
  PageInfo first;
  std::int64_t nz = 0;
  for (const fs::path& f : files) {
    tiff_error.clear();
    TiffPtr tif(TIFFOpen(f.c_str(), "r"));
    if (!tif) return DataLoss(f.string() + ": not a readable TIFF file: " + tiff_error);
    const int pages = TIFFNumberOfDirectories(tif.get());
    if (pages <= 0) return InvalidArgument(f.string() + ": empty volume (no pages)");
    auto info = ReadPageInfo(tif.get(), f.string());
    if (!info.ok()) return info.status();
    if (opened.empty()) first = info.value();
    if (info->width != first.width || info->height != first.height || info->bits != first.bits) {
      return InvalidArgument(f.string() + ": page of " + std::to_string(info->width) + " x " +
                             std::to_string(info->height) + " at " + std::to_string(info->bits) +
                             " bits differs from the first (" + std::to_string(first.width) + " x " +
                             std::to_string(first.height) + " at " + std::to_string(first.bits) + " bits)");
    }
    nz += pages;
    opened.push_back({f, std::move(tif), pages});
  }
  if (Status s = CheckDimensions(first.width, first.height, nz, o, what); !s.ok()) return s;
  auto voxel = ResolveVoxelSize(0.0, o, what);
  if (!voxel.ok()) return voxel.status();
  ScanVolume out;
  out.bits_per_sample = first.bits;
  out.grey = GreyVolume(Grid{first.width, first.height, nz, voxel.value()}, 0);
  std::int64_t z = 0;
  for (TiffFile& f : opened) {
    for (int page = 0; page < f.pages; ++page, ++z) {
      const std::string where = f.path.string() + " page " + std::to_string(page);
      if (!TIFFSetDirectory(f.tif.get(), static_cast<tdir_t>(page))) {
        return DataLoss(where + ": cannot read the page: " + tiff_error);
      }
      auto info = ReadPageInfo(f.tif.get(), where);
      if (!info.ok()) return info.status();
      if (info->width != first.width || info->height != first.height || info->bits != first.bits) {
        return InvalidArgument(where + ": page size or bit depth differs from the first page");
      }
      if (Status s = ReadPage(f.tif.get(), first, out.grey, z, where); !s.ok()) return s;
    }
  }
  out.description = (folder ? "TIFF stack of " + std::to_string(files.size()) + " files, "
                            : std::string("multi-page TIFF, ")) +
                    std::to_string(nz) + " slices of " + std::to_string(first.width) + " x " +
                    std::to_string(first.height) + " pixels, " + std::to_string(first.bits) + "-bit";
  return out;
}

// Numbered slices: sorted by the last run of digits in the file name, then by name.
StatusOr<std::vector<fs::path>> NumberedTiffs(const fs::path& folder) {
  std::vector<std::pair<std::int64_t, fs::path>> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file() || !IsTiffName(entry.path())) continue;
    const std::string stem = entry.path().stem().string();
    std::int64_t number = -1;
    std::size_t end = stem.find_last_of("0123456789");
    if (end != std::string::npos) {
      std::size_t begin = end;
      while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
      number = std::stoll(stem.substr(begin, std::min<std::size_t>(end - begin + 1, 18)));
    }
    found.emplace_back(number, entry.path());
  }
  if (ec) return NotFound(folder.string() + ": cannot list the folder: " + ec.message());
  if (found.empty()) return InvalidArgument(folder.string() + ": empty volume (no *.tif or *.tiff files)");
  std::sort(found.begin(), found.end());
  std::vector<fs::path> files;
  for (auto& f : found) files.push_back(f.second);
  return files;
}

// ----------------------------------------------------------------------------------------- raw

std::string Trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

StatusOr<ScanVolume> ReadRaw(const fs::path& header, const VolumeReadOptions& o) {
  std::ifstream in(header);
  if (!in) return NotFound(header.string() + ": cannot open the header");
  std::map<std::string, std::string> keys;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    line = Trim(line);
    if (line.empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) {
      return InvalidArgument(header.string() + ":" + std::to_string(number) + ": expected `key = value`");
    }
    keys[Trim(line.substr(0, eq))] = Trim(line.substr(eq + 1));
  }
  const std::string where = header.string();
  for (const char* required : {"data_file", "dimensions", "type"}) {
    if (!keys.count(required)) return InvalidArgument(where + ": missing `" + std::string(required) + " = …`");
  }
  for (const auto& [k, v] : keys) {
    if (k != "data_file" && k != "dimensions" && k != "type" && k != "voxel_size_m" && k != "header_bytes") {
      return InvalidArgument(where + ": unknown key `" + k +
                             "` (known: data_file, dimensions, type, voxel_size_m, header_bytes)");
    }
  }
  std::int64_t nx = 0, ny = 0, nz = 0;
  {
    std::istringstream s(keys["dimensions"]);
    std::string rest;
    if (!(s >> nx >> ny >> nz) || (s >> rest)) {
      return InvalidArgument(where + ": dimensions must be three integers `nx ny nz`, got `" +
                             keys["dimensions"] + "`");
    }
  }
  if (nx < 0 || ny < 0 || nz < 0) return InvalidArgument(where + ": dimensions must not be negative");
  const std::string type = keys["type"];
  int bytes = 0;
  bool big_endian = false;
  if (type == "uint8") {
    bytes = 1;
  } else if (type == "uint16" || type == "uint16le") {
    bytes = 2;
  } else if (type == "uint16be") {
    bytes = 2;
    big_endian = true;
  } else {
    return InvalidArgument(where + ": unsupported pixel type `" + type +
                           "` (supported: uint8, uint16 (little-endian), uint16be)");
  }
  double voxel_from_file = 0.0;
  if (keys.count("voxel_size_m")) {
    char* end = nullptr;
    voxel_from_file = std::strtod(keys["voxel_size_m"].c_str(), &end);
    if (end == keys["voxel_size_m"].c_str() || *end != '\0' || !(voxel_from_file > 0.0)) {
      return InvalidArgument(where + ": voxel_size_m must be a positive number of metres, got `" +
                             keys["voxel_size_m"] + "`");
    }
  }
  std::int64_t skip = 0;
  if (keys.count("header_bytes")) {
    char* end = nullptr;
    skip = std::strtoll(keys["header_bytes"].c_str(), &end, 10);
    if (*end != '\0' || skip < 0) return InvalidArgument(where + ": header_bytes must be a non-negative integer");
  }
  if (Status s = CheckDimensions(nx, ny, nz, o, where); !s.ok()) return s;
  auto voxel = ResolveVoxelSize(voxel_from_file, o, where);
  if (!voxel.ok()) return voxel.status();

  fs::path data = keys["data_file"];
  if (data.is_relative()) data = header.parent_path() / data;
  std::error_code ec;
  const std::uintmax_t actual = fs::file_size(data, ec);
  if (ec) return NotFound(data.string() + ": cannot open the data file named in " + where);
  const std::uintmax_t expected =
      static_cast<std::uintmax_t>(skip) + static_cast<std::uintmax_t>(nx * ny * nz * bytes);
  if (actual != expected) {
    return (actual < expected ? DataLoss : InvalidArgument)(
        data.string() + ": holds " + std::to_string(actual) + " bytes but the header (" + std::to_string(nx) +
        " x " + std::to_string(ny) + " x " + std::to_string(nz) + " voxels of " + type + ", header_bytes " +
        std::to_string(skip) + ") needs " + std::to_string(expected) +
        (actual < expected ? " (truncated file?)" : " (dimensions or type wrong?)"));
  }
  ScanVolume out;
  out.bits_per_sample = 8 * bytes;
  out.grey = GreyVolume(Grid{nx, ny, nz, voxel.value()}, 0);
  std::ifstream raw(data, std::ios::binary);
  raw.seekg(skip);
  std::vector<unsigned char> slice(static_cast<std::size_t>(nx * ny * bytes));
  for (std::int64_t z = 0; z < nz; ++z) {
    if (!raw.read(reinterpret_cast<char*>(slice.data()), static_cast<std::streamsize>(slice.size()))) {
      return DataLoss(data.string() + ": read failed at slice " + std::to_string(z));
    }
    std::uint16_t* dst = out.grey.data.data() + z * nx * ny;
    for (std::int64_t i = 0; i < nx * ny; ++i) {
      if (bytes == 1) {
        dst[i] = slice[static_cast<std::size_t>(i)];
      } else {
        const unsigned lo = slice[static_cast<std::size_t>(2 * i + (big_endian ? 1 : 0))];
        const unsigned hi = slice[static_cast<std::size_t>(2 * i + (big_endian ? 0 : 1))];
        dst[i] = static_cast<std::uint16_t>(lo | (hi << 8));
      }
    }
  }
  out.description = "raw " + type + ", " + std::to_string(nx) + " x " + std::to_string(ny) + " x " +
                    std::to_string(nz) + " voxels";
  return out;
}

// ---------------------------------------------------------------------------------------- HDF5

StatusOr<ScanVolume> ReadHdf5(const fs::path& path, const VolumeReadOptions& o) {
  const std::string where = path.string() + ":" + o.hdf5_dataset;
  try {
    H5::Exception::dontPrint();
    H5::H5File file(path.string(), H5F_ACC_RDONLY);
    if (!file.nameExists(o.hdf5_dataset)) {
      return NotFound(path.string() + ": no dataset `" + o.hdf5_dataset + "` (give its path with --dataset)");
    }
    H5::DataSet ds = file.openDataSet(o.hdf5_dataset);
    H5::DataSpace space = ds.getSpace();
    if (space.getSimpleExtentNdims() != 3) {
      return InvalidArgument(where + ": dataset has " + std::to_string(space.getSimpleExtentNdims()) +
                             " dimensions, a volume needs 3 (nz, ny, nx)");
    }
    hsize_t dims[3];
    space.getSimpleExtentDims(dims);
    const H5T_class_t cls = ds.getTypeClass();
    int bits = 0;
    if (cls == H5T_INTEGER) {
      H5::IntType it = ds.getIntType();
      if (it.getSign() == H5T_SGN_NONE && (it.getSize() == 1 || it.getSize() == 2)) bits = static_cast<int>(8 * it.getSize());
      if (bits == 0) {
        return InvalidArgument(where + ": unsupported pixel type: " + std::to_string(8 * it.getSize()) + "-bit " +
                               (it.getSign() == H5T_SGN_NONE ? "unsigned" : "signed") +
                               " integer (supported: 8- or 16-bit unsigned)");
      }
    } else {
      return InvalidArgument(where + ": unsupported pixel type: " +
                             std::string(cls == H5T_FLOAT ? "floating point" : "non-integer") +
                             " (supported: 8- or 16-bit unsigned)");
    }
    const auto nz = static_cast<std::int64_t>(dims[0]), ny = static_cast<std::int64_t>(dims[1]),
               nx = static_cast<std::int64_t>(dims[2]);
    if (Status s = CheckDimensions(nx, ny, nz, o, where); !s.ok()) return s;
    double voxel_from_file = 0.0;
    if (ds.attrExists("voxel_size_m")) voxel_from_file = h5::ReadDoubleAttribute(ds, "voxel_size_m");
    auto voxel = ResolveVoxelSize(voxel_from_file, o, where);
    if (!voxel.ok()) return voxel.status();
    ScanVolume out;
    out.bits_per_sample = bits;
    out.grey = GreyVolume(Grid{nx, ny, nz, voxel.value()}, 0);
    ds.read(out.grey.data.data(), H5::PredType::NATIVE_UINT16);
    out.description = "HDF5 dataset " + o.hdf5_dataset + ", " + std::to_string(nx) + " x " + std::to_string(ny) +
                      " x " + std::to_string(nz) + " voxels, " + std::to_string(bits) + "-bit";
    return out;
  } catch (const H5::Exception& e) {
    return DataLoss(where + ": cannot read the HDF5 volume: " + e.getDetailMsg());
  }
}

Status CheckBits(const GreyVolume& v, int bits) {
  if (bits != 8 && bits != 16) return InvalidArgument("bits_per_sample must be 8 or 16");
  if (bits == 8 && std::any_of(v.data.begin(), v.data.end(), [](std::uint16_t x) { return x > 255; })) {
    return InvalidArgument("8-bit output: grey values must be at most 255");
  }
  if (v.grid.size() <= 0) return InvalidArgument("empty volume");
  return Status::Ok();
}

Status RenameInto(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Internal(path + ": cannot rename " + tmp + ": " + ec.message());
  return Status::Ok();
}

Status WriteTiffPages(const std::string& path, const GreyVolume& v, int bits, std::int64_t z0, std::int64_t z1) {
  InstallTiffHandlers();
  const std::string tmp = path + ".tmp";
  tiff_error.clear();
  TiffPtr tif(TIFFOpen(tmp.c_str(), "w"));
  if (!tif) return Internal(tmp + ": cannot create: " + tiff_error);
  const std::size_t bytes = static_cast<std::size_t>(bits / 8);
  std::vector<unsigned char> row(static_cast<std::size_t>(v.grid.nx) * bytes);
  for (std::int64_t z = z0; z < z1; ++z) {
    TIFF* t = tif.get();
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(v.grid.nx));
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(v.grid.ny));
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(bits));
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, static_cast<std::uint16_t>(1));
    TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, static_cast<std::uint16_t>(SAMPLEFORMAT_UINT));
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, static_cast<std::uint16_t>(PHOTOMETRIC_MINISBLACK));
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, static_cast<std::uint16_t>(PLANARCONFIG_CONTIG));
    TIFFSetField(t, TIFFTAG_COMPRESSION, static_cast<std::uint16_t>(COMPRESSION_NONE));
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, static_cast<std::uint32_t>(16));
    if (z1 - z0 > 1) {
      TIFFSetField(t, TIFFTAG_SUBFILETYPE, static_cast<std::uint32_t>(FILETYPE_PAGE));
      TIFFSetField(t, TIFFTAG_PAGENUMBER, static_cast<std::uint16_t>(z - z0), static_cast<std::uint16_t>(z1 - z0));
    }
    for (std::int64_t y = 0; y < v.grid.ny; ++y) {
      for (std::int64_t x = 0; x < v.grid.nx; ++x) {
        const std::uint16_t value = v(x, y, z);
        if (bytes == 1) {
          row[static_cast<std::size_t>(x)] = static_cast<unsigned char>(value);
        } else {
          std::memcpy(row.data() + 2 * x, &value, 2);
        }
      }
      if (TIFFWriteScanline(t, row.data(), static_cast<std::uint32_t>(y), 0) < 0) {
        return Internal(tmp + ": write failed: " + tiff_error);
      }
    }
    if (!TIFFWriteDirectory(t)) return Internal(tmp + ": write failed: " + tiff_error);
  }
  tif.reset();
  return RenameInto(tmp, path);
}

}  // namespace

StatusOr<ScanVolume> ReadVolume(const std::string& path_string, const VolumeReadOptions& options) {
  const fs::path path(path_string);
  std::error_code ec;
  if (!fs::exists(path, ec)) return NotFound(path_string + ": no such file or folder");
  if (options.max_voxels <= 0) return InvalidArgument("max_voxels must be positive");
  VolumeFormat format = options.format;
  if (format == VolumeFormat::kAuto) {
    const std::string e = Lower(path.extension().string());
    if (fs::is_directory(path, ec) || e == ".tif" || e == ".tiff") {
      format = VolumeFormat::kTiff;
    } else if (e == ".hdr") {
      format = VolumeFormat::kRaw;
    } else if (e == ".h5" || e == ".hdf5") {
      format = VolumeFormat::kHdf5;
    } else {
      return InvalidArgument(path_string + ": unknown volume format `" + e +
                             "` (expected .tif/.tiff, a folder of numbered TIFF slices, a raw header .hdr, or .h5)");
    }
  }
  switch (format) {
    case VolumeFormat::kTiff:
      if (fs::is_directory(path, ec)) {
        auto files = NumberedTiffs(path);
        if (!files.ok()) return files.status();
        return ReadTiff(files.value(), true, path_string, options);
      }
      return ReadTiff({path}, false, path_string, options);
    case VolumeFormat::kRaw:
      return ReadRaw(path, options);
    case VolumeFormat::kHdf5:
      return ReadHdf5(path, options);
    case VolumeFormat::kAuto:
      break;
  }
  return Internal("unreachable volume format");
}

Status WriteTiffVolume(const std::string& path, const GreyVolume& volume, int bits_per_sample) {
  if (Status s = CheckBits(volume, bits_per_sample); !s.ok()) return s;
  return WriteTiffPages(path, volume, bits_per_sample, 0, volume.grid.nz);
}

Status WriteTiffSlices(const std::string& folder, const std::string& prefix, const GreyVolume& volume,
                       int bits_per_sample) {
  if (Status s = CheckBits(volume, bits_per_sample); !s.ok()) return s;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return Internal(folder + ": cannot create: " + ec.message());
  for (std::int64_t z = 0; z < volume.grid.nz; ++z) {
    char name[32];
    std::snprintf(name, sizeof name, "%04lld.tif", static_cast<long long>(z));
    if (Status s = WriteTiffPages((fs::path(folder) / (prefix + name)).string(), volume, bits_per_sample, z, z + 1);
        !s.ok()) {
      return s;
    }
  }
  return Status::Ok();
}

Status WriteRawVolume(const std::string& header_path, const std::string& data_file, const GreyVolume& volume,
                      int bits_per_sample) {
  if (Status s = CheckBits(volume, bits_per_sample); !s.ok()) return s;
  const fs::path data = fs::path(header_path).parent_path() / data_file;
  {
    std::ofstream out(data.string() + ".tmp", std::ios::binary);
    for (const std::uint16_t v : volume.data) {
      const unsigned char b[2] = {static_cast<unsigned char>(v & 0xff), static_cast<unsigned char>(v >> 8)};
      out.write(reinterpret_cast<const char*>(b), bits_per_sample / 8);
    }
    if (!out) return Internal(data.string() + ".tmp: write failed");
  }
  if (Status s = RenameInto(data.string() + ".tmp", data.string()); !s.ok()) return s;
  {
    std::ofstream out(header_path + ".tmp");
    char voxel[64];
    std::snprintf(voxel, sizeof voxel, "%.9g", volume.grid.voxel_size_m);
    out << "# graindem raw volume header\n"
        << "data_file = " << data_file << "\n"
        << "dimensions = " << volume.grid.nx << " " << volume.grid.ny << " " << volume.grid.nz << "\n"
        << "type = " << (bits_per_sample == 8 ? "uint8" : "uint16") << "\n"
        << "voxel_size_m = " << voxel << "\n";
    if (!out) return Internal(header_path + ".tmp: write failed");
  }
  return RenameInto(header_path + ".tmp", header_path);
}

Status WriteHdf5Volume(const std::string& path, const std::string& dataset, const GreyVolume& volume,
                       int bits_per_sample) {
  if (Status s = CheckBits(volume, bits_per_sample); !s.ok()) return s;
  const std::string tmp = path + ".tmp";
  try {
    H5::Exception::dontPrint();
    {
      H5::H5File file(tmp, H5F_ACC_TRUNC);
      const hsize_t dims[3] = {static_cast<hsize_t>(volume.grid.nz), static_cast<hsize_t>(volume.grid.ny),
                               static_cast<hsize_t>(volume.grid.nx)};
      H5::DataSpace space(3, dims);
      const H5::PredType& type = bits_per_sample == 8 ? H5::PredType::STD_U8LE : H5::PredType::STD_U16LE;
      H5::LinkCreatPropList links;
      links.setCreateIntermediateGroup(true);  // "ct/grey" creates the group ct
      H5::DataSet ds = file.createDataSet(dataset, type, space, H5::DSetCreatPropList::DEFAULT,
                                          H5::DSetAccPropList::DEFAULT, links);
      ds.write(volume.data.data(), H5::PredType::NATIVE_UINT16);
      h5::WriteAttribute(ds, "voxel_size_m", volume.grid.voxel_size_m);
    }
  } catch (const H5::Exception& e) {
    return Internal(tmp + ": " + e.getDetailMsg());
  }
  return RenameInto(tmp, path);
}

}  // namespace graindem::imaging
