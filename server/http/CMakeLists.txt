# The operations endpoint of graindemd (Prometheus metrics, JSON status feed, dashboard) over
# cpp-httplib, and graindem-health, the gRPC health probe for containers and scripts.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(graindem_ops_http metrics.cc ops_server.cc dashboard.cc)
target_link_libraries(graindem_ops_http PUBLIC graindem_server gRPC::grpc++
  PRIVATE PkgConfig::HTTPLIB graindem_warnings)

add_executable(graindem-health health_probe.cc)
target_link_libraries(graindem-health PRIVATE graindem_jobs gRPC::grpc++ CLI11::CLI11 graindem_warnings)
set_target_properties(graindem-health PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
