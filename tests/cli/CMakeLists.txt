# Runs the real graindem executable.
graindem_test(cli_tests SOURCES test_cli.cc LIBS graindem_engine)
add_dependencies(cli_tests graindem)
