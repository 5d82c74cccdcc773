# Shape pipeline: geometry primitives, spherical harmonics, meshes, mass properties, sphere
# filling (OMCM), shape templates and their library file.
add_library(graindem_shape
  ../geometry/triangle_mesh.cc
  ../geometry/icosphere.cc
  ../geometry/mass_properties.cc
  ../geometry/mesh_mass_properties.cc
  ../geometry/convex_hull.cc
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
  ../io/template_library.cc
)
target_link_libraries(graindem_shape
  PUBLIC graindem_engine Eigen3::Eigen HDF5::HDF5
  PRIVATE graindem_warnings)
