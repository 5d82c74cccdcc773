graindem_test(engine_tests
  SOURCES
    test_contact_theory.cc
  LIBS graindem_engine)
