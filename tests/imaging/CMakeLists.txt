# µCT image pipeline: readers, each filter on hand-checked volumes, and the synthetic scan of
# real sand particles end to end. Engine tests (they also run under the sanitizers).
find_package(TIFF REQUIRED)
graindem_test(imaging_tests
  SOURCES
    test_volume_io.cc
    test_filters.cc
    test_ct_pipeline.cc
  LIBS graindem_imaging TIFF::TIFF)
