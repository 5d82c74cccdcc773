// Reading and writing µCT volumes in the formats scanners and their software export:
//  - TIFF: one multi-page file (one page per z slice), or a folder of numbered single- or
//    multi-page files (slices in the order of the number in their names); 8- or 16-bit
//    unsigned greyscale, one sample per pixel, strips or tiles, any compression libtiff decodes.
//  - Raw: a small text header (`*.hdr`, lines `key = value`) next to the binary data:
//        data_file = scan.raw         # relative to the header's folder
//        dimensions = 512 512 400     # nx ny nz, x fastest, then y, then z
//        type = uint16                # uint8, uint16 (little-endian) or uint16be
//        voxel_size_m = 32.65e-6      # optional here, then --voxel-size is required
//        header_bytes = 0             # optional: bytes to skip at the start of data_file
//    The data file must hold exactly header_bytes + nx·ny·nz·bytes per voxel.
//  - HDF5: a 3-D dataset of uint8 or uint16 with dimensions (nz, ny, nx) (z slowest, as
//    h5py/numpy write a stack of slices), optionally with a `voxel_size_m` attribute.
// Every reader checks the dimensions against max_voxels before allocating, refuses empty
// volumes and unsupported pixel types naming the type found, and reports truncated files.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/status.h"
#include "engine/imaging/volume.h"

namespace graindem::imaging {

enum class VolumeFormat { kAuto, kTiff, kRaw, kHdf5 };

struct VolumeReadOptions {
  VolumeFormat format = VolumeFormat::kAuto;  // auto: by extension (.tif/.tiff, folder, .hdr, .h5/.hdf5)
  // Voxel size [m]: required for TIFF; for raw/HDF5 it may come from the file instead. When
  // both are given they must agree (relative difference below 1e-6).
  double voxel_size_m = 0.0;
  // Largest accepted volume [voxels]; the pipeline needs about 12 bytes per voxel.
  std::int64_t max_voxels = std::int64_t{1} << 30;
  std::string hdf5_dataset = "volume";  // dataset path inside an HDF5 file
};

struct ScanVolume {
  GreyVolume grey;
  int bits_per_sample = 0;  // 8 or 16, as stored
  std::string description;  // e.g. "multi-page TIFF, 300 pages of 200 x 180, 16-bit"
};

// Error codes: NotFound (no such file), InvalidArgument (bad header, unsupported pixel type,
// empty, over the limit, inconsistent voxel size), DataLoss (truncated or corrupt data).
StatusOr<ScanVolume> ReadVolume(const std::string& path, const VolumeReadOptions& options = {});

// Writers (used by tests, the benchmark and for exporting phantoms). Each writes `path`.tmp
// and renames it on success. bits_per_sample: 8 (values must be ≤ 255) or 16.
Status WriteTiffVolume(const std::string& path, const GreyVolume& volume, int bits_per_sample);
// One single-page file per slice: folder/prefix0000.tif, prefix0001.tif, …
Status WriteTiffSlices(const std::string& folder, const std::string& prefix, const GreyVolume& volume,
                       int bits_per_sample);
// Writes header_path and the data file `data_file` next to it (type uint8 or uint16).
Status WriteRawVolume(const std::string& header_path, const std::string& data_file,
                      const GreyVolume& volume, int bits_per_sample);
Status WriteHdf5Volume(const std::string& path, const std::string& dataset, const GreyVolume& volume,
                       int bits_per_sample);

}  // namespace graindem::imaging
