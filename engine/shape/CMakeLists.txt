# Shape pipeline: spherical harmonics, meshes, mass properties, sphere filling (OMCM), shape
# templates, virtual sand. Below it only geometry (engine/CMakeLists.txt); the template
# library file is engine/io's.
add_library(graindem_shape
  real_spherical_harmonics.cc
  sh_surface.cc
  sh_fit.cc
  nist_sh_file.cc
  sh_mesh.cc
  gauss_legendre.cc
  sh_mass_properties.cc
  sobol_sequence.cc
  sampled_mass_properties.cc
  sphere_filling.cc
  optimized_filling.cc
  clump_fidelity.cc
  shape_descriptors.cc
  clump_accuracy.cc
  shape_template.cc
  virtual_sand.cc
)
target_link_libraries(graindem_shape
  PUBLIC graindem_geometry Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE graindem_warnings)
