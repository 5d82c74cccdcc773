# The engine/io readers against their writers: write with the writer, read back, compare every
# field the file holds, exactly (hand-made results and a two-sphere world); and the one build of
# a template library (two analytic balls). Well under a second.
graindem_test(io_tests SOURCES test_result_files.cc test_template_library_build.cc
  LIBS graindem_engine)
