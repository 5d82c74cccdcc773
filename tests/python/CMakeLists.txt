# The Python client (clients/python) against a real graindemd, with pytest (Debian
# python3-pytest). Each file is one CTest test so that ctest -j runs them side by side; each
# starts its own graindemd on a free loopback port with a temporary data folder.
set(GRAINDEM_PYTEST_ENV
  "PYTHONPATH=${GRAINDEM_PYTHON_DIR}"
  "GRAINDEM_BINARY_DIR=${PROJECT_BINARY_DIR}"
  "GRAINDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "MPLBACKEND=Agg")
foreach(name jobs templates shear_test examples results progress install)
  add_test(NAME Python.${name}
    COMMAND ${GRAINDEM_DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${GRAINDEM_PYTEST_ENV}"
    LABELS python TIMEOUT 300)
endforeach()
