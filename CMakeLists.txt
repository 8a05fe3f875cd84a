cmake_minimum_required(VERSION 3.25)
project(steadyhand VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Drift-free IMU hand tracking for game engines")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STEADYHAND_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(STEADYHAND_BUILD_TOOLS "Build the steadyhand command-line tool and emulators" ON)
option(STEADYHAND_BUILD_DEMO "Build the GLFW demo" OFF)
option(STEADYHAND_BUILD_BENCH "Build the benchmarks" OFF)
option(STEADYHAND_WITH_YOST "Build the Yost 3-Space driver, its emulator and tests (libserialport)" ON)
option(STEADYHAND_WITH_NATNET "Build the NatNet (OptiTrack) driver, its emulator and tests" ON)
if(DEFINED STEADYHAND_WITH_SERIAL)  # the 0.1 name
  message(DEPRECATION "STEADYHAND_WITH_SERIAL is now STEADYHAND_WITH_YOST")
  set(STEADYHAND_WITH_YOST ${STEADYHAND_WITH_SERIAL} CACHE BOOL "" FORCE)
  unset(STEADYHAND_WITH_SERIAL CACHE)
endif()
option(STEADYHAND_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)
# The build scikit-build-core runs for the Python package (python/pyproject.toml): the library
# is installed (component `python`) into the package as libsteadyhand.so, without a soname
# version (a wheel holds files, not symlinks).
option(STEADYHAND_PYTHON_PACKAGE "Build the native library for the Python package" OFF)
set(STEADYHAND_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address;undefined' or 'thread'")

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(SteadyhandWarnings)
include(SteadyhandSanitizers)
include(SteadyhandSelfContained)

find_package(Threads REQUIRED)
if(WIN32)
  add_compile_definitions(_USE_MATH_DEFINES)  # M_PI with -std=c++17 in mingw's <cmath>
endif()
if(CMAKE_CROSSCOMPILING AND WIN32)
  # Windows from Linux (cmake/toolchains/x86_64-w64-mingw32.cmake, docs/windows.md): the
  # header-only packages through a private include folder, GoogleTest from its sources. The Yost
  # driver uses its own Win32 serial transport there (no libserialport).
  include(SteadyhandCrossDeps)
else()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(PkgConfig REQUIRED)
  if(STEADYHAND_WITH_YOST AND NOT WIN32)
    pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
  endif()
endif()

# What an option turned off, said once at configure time.
foreach(opt YOST NATNET)
  if(NOT STEADYHAND_WITH_${opt})
    string(TOLOWER ${opt} scheme)
    message(STATUS "steadyhand: STEADYHAND_WITH_${opt}=OFF: no ${scheme}: sources, no "
                   "${scheme} emulator or commands, none of its tests or benchmarks")
  endif()
endforeach()

if(WIN32)
  # Every .exe and .dll in one folder, as Windows finds DLLs beside the program (tests, the tool).
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
add_subdirectory(native)
# The paper's experiments (static test, cube task) on the public C API, shared by the tool,
# the demo and the tests.
if(NOT STEADYHAND_FUZZ)
  add_subdirectory(native/experiments)
endif()
if(STEADYHAND_BUILD_TESTS)
  enable_testing()
endif()
# Engine bindings: each folder decides what it can build here (and says so when it cannot).
# Before the tests: tests/package checks every shipped binary they define.
if(NOT STEADYHAND_FUZZ)
  add_subdirectory(unity_plugin/Build~ unity_plugin)  # the package's build files live in Build~
  add_subdirectory(godot_plugin)
endif()
if(STEADYHAND_BUILD_TESTS)
  if(WIN32)
    # The Windows build runs the portable part of the suite under Wine (tests/windows).
    if(CMAKE_CROSSCOMPILING)
      steadyhand_cross_gtest()
    else()
      find_package(GTest REQUIRED)
    endif()
    add_subdirectory(tests/windows)
  else()
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
  endif()
endif()
if(STEADYHAND_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(STEADYHAND_BUILD_DEMO)
  add_subdirectory(demo)
endif()
