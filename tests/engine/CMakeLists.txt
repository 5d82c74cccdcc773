graindem_test(engine_tests
  SOURCES
    test_contact_theory.cc
    test_friction.cc
    test_world.cc
    test_clumps.cc
  LIBS graindem_engine)

# Same scenes run by LIGGGHTS (skipped where it is not installed; CI installs it).
graindem_test(liggghts_crosscheck_tests
  SOURCES test_liggghts_crosscheck.cc
  LIBS graindem_liggghts_driver)

# The direct shear box and consolidation in LIGGGHTS beside graindem (skipped without it).
graindem_test(liggghts_shear_tests
  SOURCES test_liggghts_shear.cc
  LIBS graindem_liggghts_driver)
