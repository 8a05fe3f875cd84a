# The installed SDK as a user gets it (issue 15): install the `sdk` component into a fresh
# prefix, then build and run a consumer with find_package(steadyhand CONFIG REQUIRED) and with
# pkg-config. Linux plain builds only (an uninstrumented consumer cannot load a sanitizer build).
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux" OR NOT STEADYHAND_SANITIZE STREQUAL "")
  message(STATUS "steadyhand: package consumer test off (Linux plain builds only)")
  return()
endif()
add_test(NAME package.consumer_builds_against_the_installed_sdk
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DGENERATOR=${CMAKE_GENERATOR} -DC_COMPILER=${CMAKE_C_COMPILER}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_package.cmake)
set_tests_properties(package.consumer_builds_against_the_installed_sdk PROPERTIES
  LABELS package TIMEOUT 120)

# The SDK archive of the release (tools/package.sh) as a user unpacks it: the same consumer,
# both ways, against the unpacked folder (no install step).
set(_sh_unpacked ${CMAKE_CURRENT_BINARY_DIR}/unpacked)
set(_sh_sdk_root ${_sh_unpacked}/sdk-linux-x86_64/steadyhand-sdk-${PROJECT_VERSION}-linux-x86_64)
add_test(NAME package.consumer_builds_against_the_sdk_archive
  COMMAND ${CMAKE_COMMAND} -DPREFIX=${_sh_sdk_root}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work-archive -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DGENERATOR=${CMAKE_GENERATOR} -DC_COMPILER=${CMAKE_C_COMPILER}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_package.cmake)
set_tests_properties(package.consumer_builds_against_the_sdk_archive PROPERTIES
  LABELS package TIMEOUT 120 FIXTURES_REQUIRED package_unpacked)

# Issue 17 part 2 (b, c): the shipped binaries need only glibc's libraries (libstdc++ and libgcc
# are linked in; libserialport is loaded with dlopen), and the highest GLIBC_ symbol version
# they use is the minimum glibc the README states. Only where the static flags apply (not in
# sanitizer builds: cmake/SteadyhandSelfContained.cmake).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_FOUND OR NOT STEADYHAND_SELF_CONTAINED)
  message(STATUS "steadyhand: shipped-binary and artifact tests off (need python3 and a plain "
                 "GCC build)")
  return()
endif()
get_property(_sh_shipped GLOBAL PROPERTY STEADYHAND_SHIPPED_TARGETS)
set(_sh_shipped_files "")
foreach(t ${_sh_shipped})
  list(APPEND _sh_shipped_files $<TARGET_FILE:${t}>)
endforeach()
add_test(NAME package.shipped_binaries_need_only_glibc
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_deps.py
          --readme ${PROJECT_SOURCE_DIR}/README.md ${_sh_shipped_files})
set_tests_properties(package.shipped_binaries_need_only_glibc PROPERTIES LABELS package TIMEOUT 60)
# The check's own check: a test executable (libstdc++ and libgcc_s from the system) is caught.
add_test(NAME package.dependency_check_catches_libstdcxx
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_deps.py --expect-failure
          $<TARGET_FILE:yost_codec_tests>)
set_tests_properties(package.dependency_check_catches_libstdcxx PROPERTIES LABELS package TIMEOUT 60)

# Issue 17 part 3, on the dev build's binaries (a release build would double CI's build time;
# tools/package.sh makes the real ones from release builds with the same assembler): install the
# components, assemble the Linux artifacts, open each as a user would.
set(_sh_stage ${CMAKE_CURRENT_BINARY_DIR}/stage/linux-x86_64)
set(_sh_dist ${CMAKE_CURRENT_BINARY_DIR}/dist)
set(_sh_skip "")
set(_sh_components sdk unity)
if(TARGET steadyhand_godot)
  list(APPEND _sh_components godot)
else()
  set(_sh_skip --skip godot)
endif()
add_test(NAME package.artifacts_assemble
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSTAGE=${_sh_stage}
          "-DCOMPONENTS=${_sh_components}" -DPYTHON=${Python3_EXECUTABLE}
          -DASSEMBLE=${PROJECT_SOURCE_DIR}/tools/packaging/assemble.py
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DDIST=${_sh_dist}
          "-DSKIP=${_sh_skip}" -P ${CMAKE_CURRENT_SOURCE_DIR}/stage_and_assemble.cmake)
set_tests_properties(package.artifacts_assemble PROPERTIES
  LABELS package TIMEOUT 180 FIXTURES_SETUP package_artifacts)
add_test(NAME package.artifacts_open_as_a_user
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_artifacts.py
          --source ${PROJECT_SOURCE_DIR} --version ${PROJECT_VERSION} --dist ${_sh_dist}
          --work ${_sh_unpacked} --platform linux-x86_64 ${_sh_skip})
set_tests_properties(package.artifacts_open_as_a_user PROPERTIES LABELS package TIMEOUT 120
  FIXTURES_REQUIRED package_artifacts FIXTURES_SETUP package_unpacked)

# Issue 17 part 2 (a): the unpacked artifacts with the system's libserialport hidden.
if(STEADYHAND_WITH_YOST)
  add_executable(artifact_probe artifact_probe.c ${PROJECT_SOURCE_DIR}/tests/drivers/yost/pty_shim.c)
  target_include_directories(artifact_probe PRIVATE ${PROJECT_SOURCE_DIR}/native/include
                                                    ${PROJECT_BINARY_DIR}/generated/include)
  target_link_libraries(artifact_probe PRIVATE ${CMAKE_DL_LIBS})
  target_link_options(artifact_probe PRIVATE "LINKER:--export-dynamic-symbol=ioctl")
  steadyhand_warnings(artifact_probe)
  add_test(NAME package.artifacts_run_without_system_libserialport
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/isolated_run.sh $<TARGET_FILE:artifact_probe>
            ${_sh_unpacked} ${PROJECT_VERSION})
  set_tests_properties(package.artifacts_run_without_system_libserialport PROPERTIES
    LABELS "package;yost" TIMEOUT 120 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED package_unpacked
    RUN_SERIAL ON)
endif()
