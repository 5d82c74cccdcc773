include(GoogleTest)

# graindem_test(NAME SOURCES... [LIBS ...]): one GoogleTest executable, its tests registered
# with CTest. Engine tests need only graindem_engine (they also run under the sanitizers).
function(graindem_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main graindem_warnings)
  target_compile_definitions(${name} PRIVATE
    GRAINDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRAINDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

add_subdirectory(arch)
add_subdirectory(support)
add_subdirectory(engine)
add_subdirectory(shape)
add_subdirectory(imaging)
add_subdirectory(scenes)
add_subdirectory(stability)
if(NOT GRAINDEM_ENGINE_ONLY)
  add_subdirectory(jobs)
  add_subdirectory(cli)
  add_subdirectory(server)
  add_subdirectory(e2e)
  add_subdirectory(deploy)
  add_subdirectory(report)
  add_subdirectory(python)
endif()
