# The engine: plain C++, knows nothing of protobuf or gRPC. One library per layer, linked as
# the layers' arrows go (docs/architecture.md; tests/arch/check_layers.sh fails on an include
# against them):
#   core ← geometry ← shape
#   core ← geometry ← physics ← analysis ← scenes (→ shape) ← io (→ shape) ; imaging → shape, io
# graindem_engine is all of them, for executables and tests that use the whole engine.
add_library(graindem_geometry
  geometry/triangle_mesh.cc
  geometry/icosphere.cc
  geometry/mass_properties.cc
  geometry/mesh_mass_properties.cc
  geometry/convex_hull.cc
)
target_link_libraries(graindem_geometry PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE graindem_warnings)

add_subdirectory(shape)

add_library(graindem_physics
  physics/material.cc
  physics/bodies.cc
  physics/neighbor_list.cc
  physics/integrator.cc
  physics/clump_members.cc
  physics/wall_contacts.cc
  physics/contact_kernels.cc
  physics/contact_batch.cc
  physics/stability_guards.cc
  physics/world.cc
  physics/world_state.cc
  physics/time_step.cc
)
target_compile_options(graindem_physics PRIVATE -fno-math-errno)
# The batched contact law for AVX2, chosen at run time (engine/physics/contact_batch.h); the
# rest of the build targets the generic instruction set. No fused multiply-add: the lanes must
# give the scalar law's numbers bit for bit.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(graindem_physics PRIVATE physics/contact_batch_avx2.cc)
  set_source_files_properties(physics/contact_batch_avx2.cc PROPERTIES
    COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
endif()
target_link_libraries(graindem_physics
  PUBLIC graindem_geometry Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE graindem_warnings)

add_library(graindem_analysis
  analysis/particle_contacts.cc
  analysis/stress.cc
  analysis/void_ratio.cc
  analysis/coordination_number.cc
  analysis/fabric_tensor.cc
  analysis/rose_histogram.cc
  analysis/strong_contacts.cc
  analysis/friction_mobilisation.cc
  analysis/mohr_coulomb.cc
)
target_compile_options(graindem_analysis PRIVATE -fno-math-errno)
target_link_libraries(graindem_analysis PUBLIC graindem_physics PRIVATE graindem_warnings)

add_library(graindem_scenes
  scenes/scene.cc
  scenes/stage.cc
  scenes/sphere_bed.cc
  scenes/servo.cc
  scenes/specimen.cc
  scenes/template_shape_source.cc
  scenes/direct_shear.cc
  scenes/campaign.cc
)
target_compile_options(graindem_scenes PRIVATE -fno-math-errno)
target_link_libraries(graindem_scenes
  PUBLIC graindem_analysis graindem_shape OpenMP::OpenMP_CXX
  PRIVATE graindem_warnings)

# Readers and writers, one pair of files per file kind: run (scene) results, specimens, shear
# test and campaign results, template libraries, and their XDMF sidecars.
add_library(graindem_io
  io/h5.cc
  io/file_info.cc
  io/durable_file.cc
  io/run_file.cc
  io/specimen_file.cc
  io/shear_result.cc
  io/xdmf.cc
)
target_compile_options(graindem_io PRIVATE -fno-math-errno)
# Compiled as before, without -fno-math-errno (it was part of the shape library).
target_sources(graindem_io PRIVATE io/template_library.cc)
target_link_libraries(graindem_io
  PUBLIC graindem_scenes graindem_shape HDF5::HDF5
  PRIVATE graindem_warnings)

add_library(graindem_engine INTERFACE)
target_link_libraries(graindem_engine INTERFACE
  graindem_geometry graindem_shape graindem_physics graindem_analysis graindem_scenes graindem_io)

add_subdirectory(imaging)
