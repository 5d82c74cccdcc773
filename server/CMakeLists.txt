find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# Job runner and every proto ↔ engine mapping: spec (proto) → engine job → result, progress,
# snapshots and templates → proto, the template catalog jobs name their templates in. Shared by
# the server and the client's local mode (`graindem run --local` runs job specs as graindemd
# does); it knows nothing of gRPC services.
add_library(graindem_jobs
  jobs/scene_from_proto.cc
  jobs/lab_job_from_proto.cc
  jobs/job_from_spec.cc
  jobs/template_to_proto.cc
  jobs/template_catalog.cc
  jobs/progress_to_proto.cc
  jobs/result_to_proto.cc
  jobs/snapshot_to_proto.cc
  jobs/checkpoint_file.cc
  jobs/lab_checkpoint_file.cc
  jobs/result_segments.cc
  jobs/scene_job_runner.cc
  jobs/lab_job_runner.cc
  jobs/template_job_runner.cc)
target_link_libraries(graindem_jobs PUBLIC graindem_engine graindem_proto OpenMP::OpenMP_CXX
  PRIVATE graindem_warnings)

# File digests (SHA-256): the server describes result files, the client checks what it fetched.
add_library(graindem_digest sha256.cc)
target_link_libraries(graindem_digest PRIVATE OpenSSL::Crypto graindem_warnings)

# The server's own checks: the engine → gRPC status mapping and job-spec validation (names and
# this server's limits).
add_library(graindem_service_common service_status.cc job_validation.cc)
target_link_libraries(graindem_service_common PUBLIC graindem_jobs gRPC::grpc++
  PRIVATE graindem_warnings)

# The durable job store: one folder per job (record, checkpoint, result). Below the job manager;
# it knows nothing of server/jobs.
add_library(graindem_store store/job_store.cc)
target_link_libraries(graindem_store PUBLIC graindem_io graindem_proto PRIVATE graindem_warnings)

# The server: services, job manager, auth.
add_library(graindem_server
  auth.cc
  blocking_pool.cc
  job_manager.cc
  jobs_service.cc
  page_token.cc
  server_template_catalog.cc
  templates_service.cc)
target_link_libraries(graindem_server PUBLIC graindem_service_common graindem_digest graindem_store graindem_jobs graindem_shape
  gRPC::grpc++ spdlog::spdlog PRIVATE graindem_warnings)

add_subdirectory(http)

add_executable(graindemd main.cc)
target_link_libraries(graindemd PRIVATE graindem_server graindem_ops_http gRPC::grpc++_reflection
  CLI11::CLI11 spdlog::spdlog graindem_warnings)
set_target_properties(graindemd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
