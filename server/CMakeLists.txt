find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# Job runner: spec (proto) → engine → result. Shared by the server and the client's local mode.
add_library(graindem_jobs
  jobs/scene_from_proto.cc
  jobs/checkpoint_file.cc
  jobs/result_segments.cc
  jobs/scene_job_runner.cc
  store/atomic_file.cc)
target_link_libraries(graindem_jobs PUBLIC graindem_engine graindem_proto OpenMP::OpenMP_CXX
  PRIVATE graindem_warnings)

# The long-running server (grows with the service issue).
add_executable(graindemd main.cc)
target_link_libraries(graindemd PRIVATE graindem_jobs gRPC::grpc++ gRPC::grpc++_reflection
  CLI11::CLI11 spdlog::spdlog graindem_warnings)
