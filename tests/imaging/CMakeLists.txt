# µCT image pipeline: readers, each filter on hand-checked volumes, and the synthetic scan of
# real sand particles end to end. Engine tests (they also run under the sanitizers).
find_package(TIFF REQUIRED)
graindem_test(imaging_tests
  SOURCES
    test_volume_io.cc
    test_filters.cc
    test_ct_pipeline.cc
  LIBS graindem_imaging TIFF::TIFF)

# `graindem templates from-ct` through the real executable.
if(NOT GRAINDEM_ENGINE_ONLY)
  graindem_test(imaging_cli_tests SOURCES test_ct_command.cc LIBS graindem_imaging)
  add_dependencies(imaging_cli_tests graindem)
endif()
