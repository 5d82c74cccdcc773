# The physics, shape and analysis library. Plain C++; knows nothing of protobuf or gRPC.
add_library(graindem_engine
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
  scenes/scene.cc
  scenes/stage.cc
  scenes/scene_runner.cc
  scenes/sphere_bed.cc
  io/h5.cc
  io/durable_file.cc
  io/run_file.cc
  analysis/particle_contacts.cc
  analysis/stress.cc
  analysis/void_ratio.cc
  analysis/coordination_number.cc
  analysis/fabric_tensor.cc
  analysis/rose_histogram.cc
  analysis/strong_contacts.cc
  analysis/friction_mobilisation.cc
  analysis/mohr_coulomb.cc
  scenes/servo.cc
  scenes/specimen.cc
  scenes/template_shape_source.cc
  scenes/direct_shear.cc
  io/specimen_file.cc
  scenes/campaign.cc
  io/shear_result.cc
  io/xdmf.cc
)
target_compile_options(graindem_engine PRIVATE -fno-math-errno)
# The batched contact law for AVX2, chosen at run time (engine/physics/contact_batch.h); the
# rest of the build targets the generic instruction set. No fused multiply-add: the lanes must
# give the scalar law's numbers bit for bit.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(graindem_engine PRIVATE physics/contact_batch_avx2.cc)
  set_source_files_properties(physics/contact_batch_avx2.cc PROPERTIES
    COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
endif()
target_link_libraries(graindem_engine
  PUBLIC Eigen3::Eigen HDF5::HDF5 OpenMP::OpenMP_CXX
  PRIVATE graindem_warnings)
add_subdirectory(shape)
add_subdirectory(imaging)
