cmake_minimum_required(VERSION 3.25)
project(capsule VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Hypersonic aerodynamics and flight dynamics of blunt re-entry capsules")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are linked into the Python extension (python/) as well as the programs: position-
# independent code, without GCC's -fPIC assumption that an exported function may be interposed
# (which would keep it from being inlined within its own library and slow the programs).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAPSULE_BUILD_TESTS "Build the Catch2 test binaries" ON)
option(CAPSULE_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(CAPSULE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAPSULE_FUZZ "Build the libFuzzer targets (tests/fuzz; clang only), the project instrumented for them" OFF)

# CGAL's CMake module switches BUILD_TESTING off, so CTest comes first.
include(CTest)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CapsuleWarnings)
include(CapsuleLibrary)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp 5.2 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CGAL REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 2 REQUIRED CONFIG)
find_package(pugixml REQUIRED)
# Boost.Odeint and Boost.Math: header-only (Debian libboost-dev).
find_package(Boost 1.74 REQUIRED)
# Python (the module `capsule`, python/): the system interpreter /usr/bin/python3 and Debian's
# pybind11 and numpy, never another python3 on PATH (pyenv, a virtualenv) by accident. Give
# -DPython_EXECUTABLE=... to build against another one deliberately.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/capsule/version.hpp @ONLY)

add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(aero)
add_subdirectory(dynamics)
add_subdirectory(windtunnel)
add_subdirectory(studies)
add_subdirectory(apps)
add_subdirectory(python)
add_subdirectory(examples)

if(CAPSULE_BUILD_TESTS AND BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
if(CAPSULE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(CAPSULE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
