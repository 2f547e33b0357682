# RCC: the C++ real-time executive, its libraries, the pybind11 module and the LCM types.
# Built by scikit-build-core (pyproject.toml); `make test` runs ctest in the same build tree.
#
# Dependency rule (docs/design.md §2): core <- sim, vision, config <- executive <- apps; config reads
# TOML into core's plain structs; the executive never sees sim (apps hands it the world as a plant
# factory); bindings wrap core, config (apps' document of a simulated run), sim, vision and gate
# (the supervisor's LCM receive path, on the executive's mac). Only executive and gate link LCM.
# ctest's include_rules checks the include lines.
cmake_minimum_required(VERSION 3.25)
# The version is pyproject.toml's (scikit-build-core passes it); a plain CMake build says 0.0.0.
if(NOT DEFINED SKBUILD_PROJECT_VERSION)
  set(SKBUILD_PROJECT_VERSION 0.0.0)
endif()
project(rcc VERSION ${SKBUILD_PROJECT_VERSION} LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# Unity builds: each target's sources compile as combined translation units of
# CMAKE_UNITY_BUILD_BATCH_SIZE files, so the Eigen, OpenCV, ODE, gtest and pybind11 headers are
# parsed once per batch instead of once per file (a clean build's compile CPU about halves).
# `make test-sanitize` builds without them, so every file still compiles on its own includes.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
if(NOT DEFINED CMAKE_UNITY_BUILD_BATCH_SIZE)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)  # on 2 cores: 16 files 79 s, 8 files 86 s, a target whole 82 s
endif()

option(RCC_BUILD_TESTS "Build the GoogleTest suites (ctest)" ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # HMAC-SHA256 of commands and heartbeats (executive)
find_package(PNG REQUIRED)                          # the observation images (executive/png_encode.h)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode>=0.16)
include(RccOpenCV)      # imported targets RccOpenCV::<component> from Debian's per-module packages
include(RccLcm)         # LCM from the Python environment; rcc_lcmtypes_cpp, Python and Java types

add_subdirectory(cpp/core)
add_subdirectory(cpp/config)
add_subdirectory(cpp/sim)
add_subdirectory(cpp/vision)
add_subdirectory(cpp/executive)
add_subdirectory(cpp/gate)
add_subdirectory(cpp/apps)
add_subdirectory(cpp/bindings)

if(RCC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests/cpp)
endif()

# The mission's scenario files travel with the package (rcc run finds them beside it when it is
# not run from the source tree).
install(DIRECTORY config/scenarios/ DESTINATION rcc_supervisor/scenarios FILES_MATCHING PATTERN "*.toml")
