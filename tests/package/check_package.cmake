# Installs the `sdk` component of a build into a fresh prefix and builds a consumer against it
# the two ways a user would: find_package(steadyhand CONFIG REQUIRED) and pkg-config. Also
# asks for a version the package must refuse. Run by CTest (tests/package/CMakeLists.txt):
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DSOURCE_DIR=... -DGENERATOR=... -DC_COMPILER=...
#         -DVERSION=... -P check_package.cmake
# With -DPREFIX=<folder> instead of -DBUILD_DIR, nothing is installed: the consumer builds
# against that folder (the unpacked SDK archive of tools/package.sh).
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
if(DEFINED PREFIX)
  set(prefix ${PREFIX})
  if(NOT IS_DIRECTORY ${prefix})
    message(FATAL_ERROR "no unpacked SDK at ${prefix}")
  endif()
else()
  set(prefix ${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --component sdk)
endif()
foreach(f include/steadyhand/steadyhand.h include/steadyhand/steadyhand_version.h
          lib/cmake/steadyhand/steadyhandConfig.cmake
          lib/cmake/steadyhand/steadyhandConfigVersion.cmake lib/pkgconfig/steadyhand.pc)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()

# 1. CMake package.
set(consumer_src ${SOURCE_DIR}/tests/package/consumer)
run(${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/cmake -G ${GENERATOR}
    -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_PREFIX_PATH=${prefix} -DWANT_VERSION=${VERSION})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/cmake)
run(${WORK_DIR}/cmake/consumer)
if(NOT last_output MATCHES "consumer: steadyhand ${VERSION}")
  message(FATAL_ERROR "the CMake consumer said: ${last_output}")
endif()
message(STATUS "find_package consumer: ${last_output}")

# 2. A version the package must refuse (0.x: only the same minor is compatible).
string(REGEX REPLACE "^([0-9]+)\\.([0-9]+).*" "\\1" major "${VERSION}")
string(REGEX REPLACE "^([0-9]+)\\.([0-9]+).*" "\\2" minor "${VERSION}")
math(EXPR next_minor "${minor} + 1")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/cmake_newer
                        -G ${GENERATOR} -DCMAKE_C_COMPILER=${C_COMPILER}
                        -DCMAKE_PREFIX_PATH=${prefix} -DWANT_VERSION=${major}.${next_minor}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "version")
  message(FATAL_ERROR "find_package(steadyhand ${major}.${next_minor}) accepted ${VERSION}: ${err}")
endif()
message(STATUS "find_package(steadyhand ${major}.${next_minor}) refused ${VERSION}, as it must")

# 3. pkg-config.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
run(${PKG_CONFIG} --cflags --libs steadyhand)
string(STRIP "${last_output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run(${C_COMPILER} ${consumer_src}/consumer.c ${flags} -o ${WORK_DIR}/consumer_pc)
set(ENV{LD_LIBRARY_PATH} ${prefix}/lib)
run(${WORK_DIR}/consumer_pc)
if(NOT last_output MATCHES "consumer: steadyhand ${VERSION}")
  message(FATAL_ERROR "the pkg-config consumer said: ${last_output}")
endif()
message(STATUS "pkg-config consumer: ${last_output}")
