# The native library: internal static library (everything but the C shims) + the shared C ABI.

configure_file(${PROJECT_SOURCE_DIR}/cmake/templates/steadyhand_version.h.in
               ${PROJECT_BINARY_DIR}/generated/include/steadyhand/steadyhand_version.h @ONLY)

# Internal C++ library. Tests link it directly to reach internals; users link `steadyhand`.
add_library(steadyhand_core STATIC
  # base: errors, clocks, the seqlock, logging, URIs, names, the driver interface
  src/base/clock.cpp
  src/base/uri.cpp
  src/base/names.cpp
  src/base/log.cpp
  # filter (and the ABI's filter parameters, mapped), skeleton
  src/filter/orientation_filter.cpp
  src/filter/paper_equations.cpp
  src/filter/bias_estimator.cpp
  src/filter/gap_bridge.cpp
  src/filter/conventions.cpp
  src/filter/filter_params_map.cpp
  src/skeleton/hand_model.cpp
  src/skeleton/flexion.cpp
  # drivers: the scheme table and the simulator (the others from their folders below)
  src/drivers/driver_registry.cpp
  src/drivers/sim/glove_model.cpp
  src/drivers/sim/stress_motions.cpp
  src/drivers/sim/sim_driver.cpp
  # core: the tracker and its parts
  src/core/tracker.cpp
  src/core/tracker_record.cpp
  src/core/source_host.cpp
  src/core/events.cpp
  src/core/calibration_file.cpp
)
target_include_directories(steadyhand_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_SOURCE_DIR}/src
  ${PROJECT_BINARY_DIR}/generated/include)
target_link_libraries(steadyhand_core PUBLIC Eigen3::Eigen Threads::Threads
                                      PRIVATE nlohmann_json::nlohmann_json)
steadyhand_warnings(steadyhand_core)

# The drivers add their sources to steadyhand_core from their own folders (the optional ones
# under their STEADYHAND_WITH_* option); the recording format and the replay driver always.
add_subdirectory(src/drivers/yost)  # its codec always (tests, fuzzing); the driver if WITH_YOST
if(STEADYHAND_WITH_NATNET)
  add_subdirectory(src/drivers/natnet)
endif()
add_subdirectory(src/drivers/replay)
add_subdirectory(src/record)

# The C shims, compiled once and used by the shared library and by an in-tree static library
# (the command-line tool and internal tests link that one, so they share one copy of the core).
add_library(steadyhand_api_obj OBJECT
  src/api/api_common.cpp
  src/api/handle_registry.cpp
  src/api/api_tracker.cpp
  src/api/api_filter.cpp
  src/api/api_misc.cpp
)
target_link_libraries(steadyhand_api_obj PRIVATE steadyhand_core)
target_compile_definitions(steadyhand_api_obj PRIVATE SH_BUILDING=1)
set_target_properties(steadyhand_api_obj PROPERTIES
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
steadyhand_warnings(steadyhand_api_obj)

# The public shared library.
add_library(steadyhand SHARED $<TARGET_OBJECTS:steadyhand_api_obj>)
add_library(steadyhand::steadyhand ALIAS steadyhand)
target_include_directories(steadyhand PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(steadyhand PRIVATE steadyhand_core)
# Only the C API leaves the shared library (exports.map): the static parts linked into it (the
# core, the drivers, their C++ and template symbols) stay inside. A Windows DLL exports only
# SH_API anyway.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(steadyhand PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
  set_property(TARGET steadyhand APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
endif()
set_target_properties(steadyhand PROPERTIES
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# Static twin for in-tree tools and white-box tests.
add_library(steadyhand_static STATIC $<TARGET_OBJECTS:steadyhand_api_obj>)
target_link_libraries(steadyhand_static PUBLIC steadyhand_core)

# The SDK: the shared library, its header and a CMake package (find_package(steadyhand CONFIG))
# and a pkg-config file, all in the install component `sdk` (tests/package builds a consumer
# against it).
include(CMakePackageConfigHelpers)
install(TARGETS steadyhand EXPORT steadyhandTargets COMPONENT sdk
        LIBRARY DESTINATION lib ARCHIVE DESTINATION lib RUNTIME DESTINATION bin
        INCLUDES DESTINATION include)
install(FILES include/steadyhand/steadyhand.h
              ${PROJECT_BINARY_DIR}/generated/include/steadyhand/steadyhand_version.h
        DESTINATION include/steadyhand COMPONENT sdk)
install(EXPORT steadyhandTargets NAMESPACE steadyhand:: DESTINATION lib/cmake/steadyhand
        COMPONENT sdk)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/templates/steadyhandConfig.cmake.in
  ${PROJECT_BINARY_DIR}/generated/steadyhandConfig.cmake INSTALL_DESTINATION lib/cmake/steadyhand)
# 0.x: a minor release may change the ABI (docs/abi.md), so only the same minor matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/generated/steadyhandConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/generated/steadyhandConfig.cmake
              ${PROJECT_BINARY_DIR}/generated/steadyhandConfigVersion.cmake
        DESTINATION lib/cmake/steadyhand COMPONENT sdk)
# pkg-config: the prefix is found from the file's own place (${pcfiledir}), so it follows
# --prefix and DESTDIR.
configure_file(${PROJECT_SOURCE_DIR}/cmake/templates/steadyhand.pc.in
               ${PROJECT_BINARY_DIR}/generated/steadyhand.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/generated/steadyhand.pc DESTINATION lib/pkgconfig
        COMPONENT sdk)

if(STEADYHAND_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

# The simulator and the filter are optimised in every build: the filter stress suite and the
# scenario tests spend their time there (a debug build is ~30x slower; CI's budget).
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_source_files_properties(src/drivers/sim/glove_model.cpp src/drivers/sim/stress_motions.cpp
                              src/filter/orientation_filter.cpp src/filter/bias_estimator.cpp
                              src/filter/paper_equations.cpp src/filter/gap_bridge.cpp
                              PROPERTIES COMPILE_OPTIONS "-O2")
endif()
