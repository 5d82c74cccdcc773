graindem_test(engine_tests
  SOURCES
    test_contact_theory.cc
    test_friction.cc
    test_world.cc
  LIBS graindem_engine)
