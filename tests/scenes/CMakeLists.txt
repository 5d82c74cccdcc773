# Specimen generation, servo, direct shear, campaign and the micro/macro analysis. Small
# specimens (150–400 spheres) and sped-up walls keep the whole set within seconds in Release.
graindem_test(scenes_tests
  SOURCES
    test_analysis.cc
    test_specimen.cc
    test_direct_shear.cc
    test_stage.cc
  LIBS graindem_engine)
