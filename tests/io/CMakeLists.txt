# The engine/io readers against their writers: write with the writer, read back, compare every
# field the file holds, exactly. Hand-made results and a two-sphere world; milliseconds.
graindem_test(io_tests SOURCES test_result_files.cc LIBS graindem_engine)
