# Benchmarks (not run by CI); results and how to reproduce them: docs/performance.md.
if(TARGET graindem_liggghts_driver)
  add_executable(bench_sphere_bed sphere_bed_bench.cc)
  target_link_libraries(bench_sphere_bed PRIVATE graindem_liggghts_driver graindem_warnings)
endif()
