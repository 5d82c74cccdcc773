# Benchmarks (Google Benchmark and scene drivers). Not run by CI; see docs/performance.md.
add_executable(bench_sphere_bed sphere_bed_bench.cc)
target_link_libraries(bench_sphere_bed PRIVATE graindem_engine benchmark::benchmark graindem_warnings)
