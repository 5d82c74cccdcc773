add_executable(graindem main.cc templates_command.cc service_commands.cc lab_submit.cc report_command.cc)
target_link_libraries(graindem PRIVATE graindem_jobs graindem_service_common graindem_shape
  gRPC::grpc++ CLI11::CLI11 spdlog::spdlog graindem_warnings)
# The CLI lands next to the build root so the README's commands stay short.
set_target_properties(graindem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `templates from-ct`: the µCT image pipeline.
target_sources(graindem PRIVATE ct_command.cc)
target_link_libraries(graindem PRIVATE graindem_imaging)
