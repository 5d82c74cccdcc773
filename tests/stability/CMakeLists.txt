# Numerical-stability stress suite (docs/stability.md): reduced sizes for CI; the long variants
# are bench/accuracy_time_step.cc. Engine only, so it also runs under the sanitizers.
graindem_test(stability_tests
  SOURCES
    test_stability.cc
    test_accuracy_presets.cc
    test_clump_time_step.cc
  LIBS graindem_engine graindem_shape)
