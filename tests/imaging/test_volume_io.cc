// Volume readers: every format round-trips bit for bit, and each kind of bad input is refused
// with an error naming the problem.
#include <H5Cpp.h>
#include <gtest/gtest.h>
#include <tiffio.h>

#include <filesystem>
#include <fstream>

#include "engine/imaging/volume_io.h"

namespace graindem::imaging {
namespace {

namespace fs = std::filesystem;

class VolumeIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(GRAINDEM_BINARY_DIR) / "tests-tmp" /
           ("volume_io_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  static GreyVolume Ramp(int bits) {
    GreyVolume v(Grid{5, 4, 3, 32.65e-6}, 0);
    for (std::size_t i = 0; i < v.data.size(); ++i) {
      v.data[i] = static_cast<std::uint16_t>(bits == 8 ? (i * 7) % 256 : (i * 1031) % 65536);
    }
    return v;
  }
  static void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

  fs::path dir_;
};

TEST_F(VolumeIo, MultiPageTiffRoundTrip8And16Bit) {
  for (int bits : {8, 16}) {
    const GreyVolume v = Ramp(bits);
    const std::string path = Path("scan" + std::to_string(bits) + ".tif");
    ASSERT_TRUE(WriteTiffVolume(path, v, bits).ok());
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    VolumeReadOptions o;
    o.voxel_size_m = 32.65e-6;
    auto read = ReadVolume(path, o);
    ASSERT_TRUE(read.ok()) << read.status().message();
    EXPECT_EQ(read->bits_per_sample, bits);
    EXPECT_TRUE(read->grey.grid == v.grid);
    EXPECT_EQ(read->grey.data, v.data);
    EXPECT_NE(read->description.find("3 slices of 5 x 4"), std::string::npos) << read->description;
  }
}

TEST_F(VolumeIo, NumberedSlicesInNumericOrder) {
  const GreyVolume v = Ramp(16);
  ASSERT_TRUE(WriteTiffSlices(Path("stack"), "slice_", v, 16).ok());
  // Numeric, not lexical, order: slice_10 must come after slice_9.
  GreyVolume tall(Grid{2, 2, 11, 1e-5}, 0);
  for (std::int64_t z = 0; z < 11; ++z)
    for (std::int64_t i = 0; i < 4; ++i) tall.data[static_cast<std::size_t>(4 * z + i)] = static_cast<std::uint16_t>(z);
  fs::create_directories(Path("tall"));
  for (std::int64_t z = 0; z < 11; ++z) {
    GreyVolume slice(Grid{2, 2, 1, 1e-5}, static_cast<std::uint16_t>(z));
    ASSERT_TRUE(WriteTiffVolume(Path("tall/s" + std::to_string(z) + ".tif"), slice, 16).ok());
  }
  VolumeReadOptions o;
  o.voxel_size_m = 32.65e-6;
  auto read = ReadVolume(Path("stack"), o);
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(read->grey.data, v.data);
  o.voxel_size_m = 1e-5;
  auto read_tall = ReadVolume(Path("tall"), o);
  ASSERT_TRUE(read_tall.ok()) << read_tall.status().message();
  EXPECT_EQ(read_tall->grey.data, tall.data);
}

TEST_F(VolumeIo, RawAndHdf5RoundTripWithVoxelSizeFromTheFile) {
  for (int bits : {8, 16}) {
    const GreyVolume v = Ramp(bits);
    ASSERT_TRUE(WriteRawVolume(Path("scan.hdr"), "scan.raw", v, bits).ok());
    auto raw = ReadVolume(Path("scan.hdr"));
    ASSERT_TRUE(raw.ok()) << raw.status().message();
    EXPECT_EQ(raw->grey.data, v.data);
    EXPECT_DOUBLE_EQ(raw->grey.grid.voxel_size_m, 32.65e-6);
    ASSERT_TRUE(WriteHdf5Volume(Path("scan.h5"), "volume", v, bits).ok());
    auto h5 = ReadVolume(Path("scan.h5"));
    ASSERT_TRUE(h5.ok()) << h5.status().message();
    EXPECT_EQ(h5->grey.data, v.data);
    EXPECT_EQ(h5->bits_per_sample, bits);
    EXPECT_DOUBLE_EQ(h5->grey.grid.voxel_size_m, 32.65e-6);
  }
}

TEST_F(VolumeIo, BigEndianRawWithHeaderBytes) {
  // 2 × 1 × 1 voxels of uint16be after 3 bytes of header: values 0x0102 and 0xA0B0.
  std::ofstream(Path("be.raw"), std::ios::binary) << std::string("XYZ\x01\x02\xA0\xB0", 7);
  WriteText(Path("be.hdr"), "data_file = be.raw\ndimensions = 2 1 1\ntype = uint16be\nheader_bytes = 3\n");
  VolumeReadOptions o;
  o.voxel_size_m = 1e-5;
  auto v = ReadVolume(Path("be.hdr"), o);
  ASSERT_TRUE(v.ok()) << v.status().message();
  EXPECT_EQ(v->grey.data[0], 0x0102);
  EXPECT_EQ(v->grey.data[1], 0xA0B0);
}

TEST_F(VolumeIo, HeaderDimensionsThatDoNotMatchTheFile) {
  ASSERT_TRUE(WriteRawVolume(Path("scan.hdr"), "scan.raw", Ramp(16), 16).ok());  // 5·4·3·2 = 120 bytes
  WriteText(Path("big.hdr"), "data_file = scan.raw\ndimensions = 5 4 4\ntype = uint16\nvoxel_size_m = 1e-5\n");
  auto truncated = ReadVolume(Path("big.hdr"));
  ASSERT_FALSE(truncated.ok());
  EXPECT_EQ(truncated.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(truncated.status().message().find("holds 120 bytes"), std::string::npos) << truncated.status().message();
  EXPECT_NE(truncated.status().message().find("needs 160"), std::string::npos);
  WriteText(Path("small.hdr"), "data_file = scan.raw\ndimensions = 5 4 2\ntype = uint16\nvoxel_size_m = 1e-5\n");
  auto too_big = ReadVolume(Path("small.hdr"));
  ASSERT_FALSE(too_big.ok());
  EXPECT_EQ(too_big.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(too_big.status().message().find("dimensions or type wrong"), std::string::npos);
}

TEST_F(VolumeIo, BadHeadersAndPixelTypes) {
  std::ofstream(Path("x.raw"), std::ios::binary) << std::string(8, '\0');
  struct Case {
    std::string header, expected;
  };
  const Case cases[] = {
      {"data_file = x.raw\ndimensions = 2 2 1\ntype = float32\nvoxel_size_m = 1e-5\n", "unsupported pixel type `float32`"},
      {"data_file = x.raw\ndimensions = 2 2\ntype = uint8\nvoxel_size_m = 1e-5\n", "three integers"},
      {"data_file = x.raw\ndimensions = 0 2 2\ntype = uint8\nvoxel_size_m = 1e-5\n", "empty volume"},
      {"data_file = x.raw\ndimensions = 8 1 1\ntype = uint8\n", "no voxel size"},
      {"data_file = x.raw\ndimensions = 8 1 1\ntype = uint8\nvoxel_size_m = -3\n", "voxel_size_m must be a positive"},
      {"dimensions = 8 1 1\ntype = uint8\n", "missing `data_file"},
      {"data_file = x.raw\ndimensions = 8 1 1\ntype = uint8\nvoxel = 3\n", "unknown key `voxel`"},
  };
  for (const Case& c : cases) {
    WriteText(Path("h.hdr"), c.header);
    auto v = ReadVolume(Path("h.hdr"));
    ASSERT_FALSE(v.ok()) << c.header;
    EXPECT_NE(v.status().message().find(c.expected), std::string::npos) << v.status().message();
  }
  // HDF5: a float dataset and a 2-D dataset.
  {
    H5::H5File file(Path("bad.h5"), H5F_ACC_TRUNC);
    const hsize_t dims3[3] = {2, 2, 2}, dims2[2] = {4, 4};
    H5::DataSpace s3(3, dims3), s2(2, dims2);
    file.createDataSet("float", H5::PredType::NATIVE_FLOAT, s3);
    file.createDataSet("flat", H5::PredType::NATIVE_UINT8, s2);
  }
  VolumeReadOptions o;
  o.voxel_size_m = 1e-5;
  o.hdf5_dataset = "float";
  auto f = ReadVolume(Path("bad.h5"), o);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.status().message().find("unsupported pixel type: floating point"), std::string::npos);
  o.hdf5_dataset = "flat";
  EXPECT_NE(ReadVolume(Path("bad.h5"), o).status().message().find("a volume needs 3"), std::string::npos);
  o.hdf5_dataset = "missing";
  EXPECT_EQ(ReadVolume(Path("bad.h5"), o).status().code(), StatusCode::kNotFound);
  // TIFF: 32-bit float pixels.
  {
    TIFF* t = TIFFOpen(Path("float.tif").c_str(), "w");
    ASSERT_NE(t, nullptr);
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, 2u);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, 1u);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 32);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    float row[2] = {1.0f, 2.0f};
    TIFFWriteScanline(t, row, 0, 0);
    TIFFClose(t);
  }
  auto ft = ReadVolume(Path("float.tif"), o);
  ASSERT_FALSE(ft.ok());
  EXPECT_NE(ft.status().message().find("unsupported pixel type: 32-bit float"), std::string::npos)
      << ft.status().message();
}

TEST_F(VolumeIo, TruncatedTiffLimitAndVoxelSize) {
  GreyVolume v(Grid{64, 64, 4, 1e-5}, 1234);
  ASSERT_TRUE(WriteTiffVolume(Path("full.tif"), v, 16).ok());
  VolumeReadOptions o;
  o.voxel_size_m = 1e-5;
  ASSERT_TRUE(ReadVolume(Path("full.tif"), o).ok());
  // Cut the file in the middle of the first page's pixel data.
  fs::copy_file(Path("full.tif"), Path("cut.tif"));
  fs::resize_file(Path("cut.tif"), fs::file_size(Path("full.tif")) / 8 + 64);
  auto cut = ReadVolume(Path("cut.tif"), o);
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.status().code(), StatusCode::kDataLoss) << cut.status().message();
  // Over the configured limit: refused before reading the pixels.
  o.max_voxels = 64 * 64 * 4 - 1;
  auto big = ReadVolume(Path("full.tif"), o);
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.status().message().find("above the limit of 16383 voxels"), std::string::npos) << big.status().message();
  // TIFF has no voxel size of its own.
  auto none = ReadVolume(Path("full.tif"));
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("--voxel-size"), std::string::npos);
  // A voxel size that contradicts the file's.
  ASSERT_TRUE(WriteHdf5Volume(Path("v.h5"), "volume", v, 16).ok());
  VolumeReadOptions wrong;
  wrong.voxel_size_m = 2e-5;
  EXPECT_NE(ReadVolume(Path("v.h5"), wrong).status().message().find("the file says voxel_size_m = 1e-05 m"),
            std::string::npos);
  EXPECT_EQ(ReadVolume(Path("nothing.tif"), o).status().code(), StatusCode::kNotFound);
  WriteText(Path("scan.png"), "not a volume");
  EXPECT_NE(ReadVolume(Path("scan.png"), o).status().message().find("unknown volume format `.png`"), std::string::npos);
}

}  // namespace
}  // namespace graindem::imaging
