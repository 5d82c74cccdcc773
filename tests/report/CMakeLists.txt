# XDMF sidecars and reports, checked with h5py + xml.etree, gnuplot and headless Chromium.
graindem_test(report_tests SOURCES test_report.cc LIBS graindem_engine)
add_dependencies(report_tests graindem graindemd)
