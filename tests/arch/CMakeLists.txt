# The layer arrows (docs/architecture.md): an #include against them, or an engine library that
# compiles another folder's sources, fails this test.
find_program(GRAINDEM_ARCH_PYTHON python3 REQUIRED)
add_test(NAME Architecture.IncludesFollowTheLayerArrows
  COMMAND ${GRAINDEM_ARCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
