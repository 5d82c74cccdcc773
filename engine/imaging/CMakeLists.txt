# µCT image pipeline: volume readers (TIFF via libtiff, raw + header, HDF5), voxel filters,
# particle separation and labelling, surface points → SH fits → shape templates; phantoms.
find_package(TIFF REQUIRED)
add_library(graindem_imaging
  volume_io.cc
  filters.cc
  ct_pipeline.cc
  phantom.cc
)
target_link_libraries(graindem_imaging
  PUBLIC graindem_shape graindem_io Eigen3::Eigen HDF5::HDF5 OpenMP::OpenMP_CXX
  PRIVATE TIFF::TIFF graindem_warnings)
