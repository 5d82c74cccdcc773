cmake_minimum_required(VERSION 3.25)
project(graindem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRAINDEM_WERROR "Treat compiler warnings as errors" ON)
option(GRAINDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRAINDEM_ENGINE_ONLY "Build only the engine and its tests (no gRPC/protobuf parts)" OFF)
option(GRAINDEM_BUILD_TESTS "Build the test suite" ON)
option(GRAINDEM_BUILD_BENCH "Build the benchmarks" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Warnings apply to our own targets only (generated protobuf code is compiled without -Werror).
add_library(graindem_warnings INTERFACE)
target_compile_options(graindem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion
  -Wno-sign-conversion -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(GRAINDEM_WERROR)
  target_compile_options(graindem_warnings INTERFACE -Werror)
endif()

if(GRAINDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# Every include is written from the repository root: #include "engine/physics/world.h".
include_directories(${PROJECT_SOURCE_DIR})

add_subdirectory(engine)
if(NOT GRAINDEM_ENGINE_ONLY)
  find_package(Protobuf REQUIRED)
  find_package(gRPC CONFIG REQUIRED)
  add_subdirectory(proto)
  add_subdirectory(server)
  add_subdirectory(client)
  add_subdirectory(clients/python)
endif()

if(GRAINDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GRAINDEM_BUILD_BENCH AND NOT GRAINDEM_SANITIZE)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
