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
    test_shape_template.cc
  LIBS graindem_shape)
