add_executable(graindem main.cc templates_command.cc templates_service_commands.cc service_commands.cc lab_submit.cc report_command.cc
  report/write_report.cc report/html_page.cc report/gnuplot.cc report/figures_shear.cc
  report/figures_run.cc report/figures_templates.cc)
target_link_libraries(graindem PRIVATE graindem_jobs graindem_digest graindem_shape
  gRPC::grpc++ CLI11::CLI11 spdlog::spdlog graindem_warnings)
# The CLI lands next to the build root so the README's commands stay short.
set_target_properties(graindem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `templates from-ct`: the µCT image pipeline.
target_sources(graindem PRIVATE ct_command.cc)
target_link_libraries(graindem PRIVATE graindem_imaging)

# The built-in template library graindemd ships: the bundled NIST sand (data/nist-sand-sh) built
# with the pipeline's defaults (the optimised sphere filling, at most 30 members; figures in
# docs/template-library.md) by this client, ~5 s. The server
# finds it next to its executable (share/graindem/templates); deploy/ installs it.
set(GRAINDEM_BUILTIN_LIBRARY ${PROJECT_BINARY_DIR}/share/graindem/templates/nist-sand.h5)
file(GLOB GRAINDEM_NIST_FILES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/data/nist-sand-sh/MA106A-1-fine/*.dat)
add_custom_command(OUTPUT ${GRAINDEM_BUILTIN_LIBRARY}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/graindem/templates
  COMMAND graindem templates build ${PROJECT_SOURCE_DIR}/data/nist-sand-sh/MA106A-1-fine
          -o ${GRAINDEM_BUILTIN_LIBRARY}.tmp --no-progress > ${PROJECT_BINARY_DIR}/share/graindem/templates/nist-sand.txt
  COMMAND ${CMAKE_COMMAND} -E rename ${GRAINDEM_BUILTIN_LIBRARY}.tmp ${GRAINDEM_BUILTIN_LIBRARY}
  DEPENDS graindem ${GRAINDEM_NIST_FILES}
  COMMENT "Building the built-in template library (bundled NIST sand)"
  VERBATIM)
add_custom_target(graindem_builtin_templates ALL DEPENDS ${GRAINDEM_BUILTIN_LIBRARY})
add_dependencies(graindemd graindem_builtin_templates)
