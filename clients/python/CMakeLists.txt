# The Python client (clients/python/graindem, docs/python.md). Its graindem.v1 stubs are
# generated from proto/ with protoc and grpc_python_plugin into <build>/python, together with a
# copy of the package sources, so tests and examples import the package from there
# (PYTHONPATH=<build>/python); `pip install clients/python` generates them the same way.
find_program(GRAINDEM_PROTOC protoc REQUIRED)
find_program(GRAINDEM_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
# Debian's python3 (python3-grpcio, python3-protobuf, … from deploy/install-deps.sh); a python3
# earlier on PATH may lack them.
find_program(GRAINDEM_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
file(GLOB GRAINDEM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/graindem/*.py)
file(GLOB GRAINDEM_PYTHON_PROTOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/proto/graindem/v1/*.proto)
set(GRAINDEM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
add_custom_command(
  OUTPUT ${GRAINDEM_PYTHON_DIR}/graindem/v1/__init__.py
  COMMAND ${GRAINDEM_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/generate_stubs.py
    --proto-dir ${PROJECT_SOURCE_DIR}/proto --out ${GRAINDEM_PYTHON_DIR} --with-package
  DEPENDS ${GRAINDEM_PYTHON_SOURCES} ${GRAINDEM_PYTHON_PROTOS}
    ${CMAKE_CURRENT_SOURCE_DIR}/generate_stubs.py
  COMMENT "Python package graindem with its graindem.v1 stubs in ${GRAINDEM_PYTHON_DIR}")
add_custom_target(graindem_python ALL DEPENDS ${GRAINDEM_PYTHON_DIR}/graindem/v1/__init__.py)
