# Shape pipeline tests: geometry, spherical harmonics, mass properties, sphere filling,
# template library and the `templates` command.
graindem_test(shape_tests
  SOURCES
    test_mesh_geometry.cc
    test_spherical_harmonics.cc
    test_sh_fit.cc
    test_nist_sh_file.cc
    test_mass_properties.cc
    test_sphere_filling.cc
    test_optimized_filling.cc
    test_shape_template.cc
    test_virtual_sand.cc
    test_template_shape_source.cc
  LIBS graindem_engine)

# The `graindem templates` command, compiled here from its client source so that it is tested
# on its own (the graindem executable links the same file).
graindem_test(shape_cli_tests
  SOURCES
    test_templates_command.cc
    ${PROJECT_SOURCE_DIR}/client/templates_command.cc
  LIBS graindem_engine CLI11::CLI11 spdlog::spdlog)
# templates_command.cc registers `templates from-ct` (client/ct_command.cc, engine/imaging).
target_sources(shape_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/client/ct_command.cc)
target_link_libraries(shape_cli_tests PRIVATE graindem_imaging)
