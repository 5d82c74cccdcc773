# Benchmarks (not run by CI); results and how to reproduce them: docs/performance.md.
if(TARGET graindem_liggghts_driver)
  add_executable(bench_sphere_bed sphere_bed_bench.cc)
  target_link_libraries(bench_sphere_bed PRIVATE graindem_liggghts_driver graindem_warnings)
  # The sphere direct shear campaign in graindem and LIGGGHTS side by side
  # (docs/validation-liggghts.md).
  add_executable(bench_liggghts_shear_campaign liggghts_shear_campaign.cc)
  target_link_libraries(bench_liggghts_shear_campaign PRIVATE graindem_liggghts_driver
                                                              graindem_warnings)
  if(TARGET graindem_shape)
    add_executable(bench_multisphere multisphere_bench.cc)
    target_link_libraries(bench_multisphere PRIVATE graindem_liggghts_driver graindem_shape
                                                    graindem_warnings)
  endif()
endif()

# Shape pipeline: OMCM Table 1 on real sand, Monte Carlo vs quasi-Monte Carlo time to accuracy.
add_executable(bench_shape_omcm_table shape_omcm_table_bench.cc)
target_link_libraries(bench_shape_omcm_table PRIVATE graindem_engine graindem_warnings)
target_compile_definitions(bench_shape_omcm_table PRIVATE GRAINDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The optimised filling against the paper's, 10 to 100 spheres (docs/shape-pipeline.md).
add_executable(bench_shape_filling_table shape_filling_table_bench.cc)
target_link_libraries(bench_shape_filling_table PRIVATE graindem_engine graindem_warnings)
target_compile_definitions(bench_shape_filling_table PRIVATE GRAINDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_shape_sampling shape_sampling_bench.cc)
target_link_libraries(bench_shape_sampling PRIVATE graindem_engine graindem_warnings)
target_compile_definitions(bench_shape_sampling PRIVATE GRAINDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The paper's direct shear campaign (spheres, or clumps from a template library: graindem_shape)
# at a documented reduced cost (docs/validation.md).
add_executable(bench_direct_shear_campaign direct_shear_campaign.cc)
target_link_libraries(bench_direct_shear_campaign PRIVATE graindem_engine graindem_warnings)
# The numbering of a specimen's bodies: as inserted against along a space-filling curve.
add_executable(bench_body_order body_order_bench.cc)
target_link_libraries(bench_body_order PRIVATE graindem_engine graindem_warnings)

if(TARGET graindem_shape)
  add_executable(bench_clump_bed clump_bed_bench.cc)
  target_link_libraries(bench_clump_bed PRIVATE graindem_engine graindem_shape graindem_warnings)
  add_executable(bench_clump_cost_ratio clump_cost_ratio.cc)
  target_link_libraries(bench_clump_cost_ratio PRIVATE graindem_engine graindem_shape graindem_warnings)
  add_executable(bench_clump_shear_convergence clump_shear_convergence.cc)
  target_link_libraries(bench_clump_shear_convergence PRIVATE graindem_engine graindem_shape graindem_warnings)
endif()

if(TARGET graindem_shape)
  add_executable(bench_virtual_sand virtual_sand_report.cc)
  target_link_libraries(bench_virtual_sand PRIVATE graindem_engine graindem_warnings)
endif()

# Run time against error (time step, mass-property sampling, neighbour skin, shear knobs) and scaling
# (docs/performance.md); the scenes are shared with tests/stability.
foreach(b accuracy_time_step accuracy_neighbor_skin accuracy_shear scaling)
  if(b STREQUAL "scaling")
    add_executable(bench_scaling scaling_bench.cc)
  else()
    add_executable(bench_${b} ${b}.cc)
  endif()
  target_link_libraries(bench_${b} PRIVATE graindem_engine graindem_warnings)
  target_compile_definitions(bench_${b} PRIVATE GRAINDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
if(TARGET graindem_shape)
  add_executable(bench_accuracy_clump_time_step accuracy_clump_time_step.cc)
  target_link_libraries(bench_accuracy_clump_time_step PRIVATE graindem_engine graindem_shape graindem_warnings)
  target_include_directories(bench_accuracy_clump_time_step PRIVATE ${PROJECT_SOURCE_DIR})
  add_executable(bench_accuracy_mass_properties accuracy_mass_properties.cc)
  target_link_libraries(bench_accuracy_mass_properties PRIVATE graindem_engine graindem_warnings)
  target_compile_definitions(bench_accuracy_mass_properties PRIVATE GRAINDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# µCT image pipeline: time and peak RSS per stage on a 512³ synthetic scan (docs/imaging.md).
if(TARGET graindem_imaging)
  add_executable(bench_imaging imaging_bench.cc)
  target_link_libraries(bench_imaging PRIVATE graindem_imaging graindem_warnings)
  target_compile_definitions(bench_imaging PRIVATE GRAINDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Dashboard pollers against a running job on a real graindemd (docs/service.md).
if(TARGET graindem_proto)
  add_executable(service_pollers_bench service_pollers.cc ../tests/e2e/server_process.cc ../tests/server/sphere_drop_scene.cc)
  target_link_libraries(service_pollers_bench PRIVATE graindem_proto gRPC::grpc++ CLI11::CLI11 graindem_warnings)
  target_compile_definitions(service_pollers_bench PRIVATE GRAINDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(service_pollers_bench graindemd)
endif()

# Bitwise fingerprints of short runs: the same lines at two commits = the same physics.
add_executable(bench_trajectory_digest trajectory_digest.cc)
target_link_libraries(bench_trajectory_digest PRIVATE graindem_engine graindem_warnings)
