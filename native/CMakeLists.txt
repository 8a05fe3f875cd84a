# The native library: one static library per layer (everything but the C shims) + the shared C ABI.

configure_file(${PROJECT_SOURCE_DIR}/cmake/templates/steadyhand_version.h.in
               ${PROJECT_BINARY_DIR}/generated/include/steadyhand/steadyhand_version.h @ONLY)

# One static library per layer (docs/architecture.md "Layers"), linked only along the edges
# the picture allows; tests/layers checks them and the includes. Tests link steadyhand_core (every layer
# below the API) to reach internals; users link `steadyhand`.
#
# Private includes: a layer's sources find headers ("layer/file.hpp") only in its own include
# root, build/layer_include/<layer>, which holds links to its own folder and to the folders of
# the layers below it (its USES, transitively) — a header of any other layer does not compile.
# Everything that is not a layer (the C shims, tools, tests) sees all of native/src.
set(STEADYHAND_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(STEADYHAND_ALL_INTERNALS
    $<BUILD_INTERFACE:$<$<NOT:$<BOOL:$<TARGET_PROPERTY:STEADYHAND_LAYER>>>:${STEADYHAND_SRC}>>)

# Makes `target` (a layer's library, or a library that is part of one) compile against the
# include root of `layer`.
function(steadyhand_layer_includes target layer)
  set_target_properties(${target} PROPERTIES STEADYHAND_LAYER ${layer})
  target_include_directories(${target} PRIVATE ${PROJECT_BINARY_DIR}/layer_include/${layer})
  target_include_directories(${target} INTERFACE ${STEADYHAND_ALL_INTERNALS})
endfunction()

function(steadyhand_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;USES" ${ARGN})
  add_library(${name} STATIC ${L_SOURCES})
  target_link_libraries(${name} PUBLIC ${L_USES})
  steadyhand_warnings(${name})
  set_property(GLOBAL APPEND PROPERTY STEADYHAND_LAYER_TARGETS ${name})
  # The include root: this layer and the layers it uses, transitively.
  string(REPLACE "steadyhand_" "" layer ${name})
  set(below ${layer})
  foreach(u ${L_USES})
    get_property(c GLOBAL PROPERTY STEADYHAND_LAYERS_OF_${u})
    list(APPEND below ${c})
  endforeach()
  list(REMOVE_DUPLICATES below)
  set_property(GLOBAL PROPERTY STEADYHAND_LAYERS_OF_${name} ${below})
  set(root ${PROJECT_BINARY_DIR}/layer_include/${layer})
  file(REMOVE_RECURSE ${root})
  file(MAKE_DIRECTORY ${root})
  foreach(l ${below})
    file(CREATE_LINK ${STEADYHAND_SRC}/${l} ${root}/${l} SYMBOLIC)
  endforeach()
  steadyhand_layer_includes(${name} ${layer})
endfunction()

# base: errors, clocks, the seqlock, logging, URIs, names, UDP sockets, the driver interface,
# the sample types and the sample-tap interface. Its public include paths are the public header's folder
# and the generated version header.
# What differs between POSIX and Windows is in files of its own (docs/windows.md), chosen here.
if(WIN32)
  set(sh_base_os src/base/clock_win32.cpp src/base/udp_socket_win32.cpp
                 src/base/thread_name_win32.cpp src/base/os_file_win32.cpp)
else()
  set(sh_base_os src/base/clock.cpp src/base/udp_socket.cpp src/base/thread_name_posix.cpp
                 src/base/os_file_posix.cpp)
endif()
steadyhand_layer(steadyhand_base
  SOURCES src/base/latency_histogram.cpp src/base/uri.cpp src/base/names.cpp src/base/log.cpp
          src/base/udp_socket_common.cpp
          ${sh_base_os}
  USES Eigen3::Eigen Threads::Threads)
if(WIN32)
  target_link_libraries(steadyhand_base PUBLIC ws2_32)  # Winsock 2
  # Windows 10 API level (SetThreadDescription is still looked up at run time).
  target_compile_definitions(steadyhand_base PUBLIC _WIN32_WINNT=0x0A00 WIN32_LEAN_AND_MEAN NOMINMAX)
endif()
target_include_directories(steadyhand_base PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_BINARY_DIR}/generated/include)

# filter: the orientation filter, its parameters and their mapping from the ABI's.
steadyhand_layer(steadyhand_filter
  SOURCES src/filter/orientation_filter.cpp src/filter/paper_equations.cpp
          src/filter/bias_estimator.cpp src/filter/gap_bridge.cpp src/filter/conventions.cpp
          src/filter/filter_params_map.cpp
  USES steadyhand_base)

# skeleton: the hand model, the distal coupling, flexion events.
steadyhand_layer(steadyhand_skeleton
  SOURCES src/skeleton/hand_model.cpp src/skeleton/flexion.cpp
  USES steadyhand_base)

# record: the recording format, reader and writer thread (native/src/record).
steadyhand_layer(steadyhand_record USES steadyhand_base steadyhand_filter nlohmann_json::nlohmann_json)
add_subdirectory(src/record)

# drivers: the scheme table and the simulator here; the others from their folders, the optional
# ones under their STEADYHAND_WITH_* option.
steadyhand_layer(steadyhand_drivers
  SOURCES src/drivers/driver_registry.cpp src/drivers/sim/glove_model.cpp
          src/drivers/sim/stress_motions.cpp src/drivers/sim/sim_driver.cpp
  USES steadyhand_base steadyhand_record)
add_subdirectory(src/drivers/yost)  # its codec always (tests, fuzzing); the driver if WITH_YOST
if(STEADYHAND_WITH_NATNET)
  add_subdirectory(src/drivers/natnet)
endif()
add_subdirectory(src/drivers/replay)

# core: the tracker and its parts.
steadyhand_layer(steadyhand_core
  SOURCES src/core/tracker.cpp src/core/source_host.cpp src/core/channel_registry.cpp
          src/core/sample_pipeline.cpp src/core/pose_reader.cpp src/core/optical_match.cpp
          src/core/flex_state.cpp src/core/calibration.cpp src/core/calibration_file.cpp
          src/core/tap_set.cpp src/core/tracker_config.cpp src/core/events.cpp
  USES steadyhand_base steadyhand_filter steadyhand_skeleton steadyhand_drivers)
target_link_libraries(steadyhand_core PRIVATE nlohmann_json::nlohmann_json)

# output: the pose outputs (vmc://, osc://): the OSC codec, the VMC mapping, the sender thread.
# It reads hands through a function the API layer hands it, so it needs no core.
steadyhand_layer(steadyhand_output
  SOURCES src/output/osc.cpp src/output/vmc_mapping.cpp src/output/output_config.cpp
          src/output/frame_encoder.cpp src/output/pose_output.cpp src/output/output_set.cpp
  USES steadyhand_base steadyhand_filter steadyhand_skeleton)

# tasks: the paper's experiments behind the C API (the cube task's state machine and Table 1,
# docs/cube-task.md). It reads only what a front end feeds it (public-header poses and events).
steadyhand_layer(steadyhand_tasks
  SOURCES src/tasks/cube_task.cpp
  USES steadyhand_base)

# Each layer's link edges, for tests/layers (the same picture as the includes): one line per
# layer, "target: the libraries it links".
get_property(layer_targets GLOBAL PROPERTY STEADYHAND_LAYER_TARGETS)
set(layer_links "")
foreach(t ${layer_targets})
  string(APPEND layer_links "${t}: $<JOIN:$<TARGET_PROPERTY:${t},LINK_LIBRARIES>, >\n")
endforeach()
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/generated/layer_links.txt CONTENT "${layer_links}")

# The C shims, compiled once and used by the shared library and by an in-tree static library
# (the command-line tool and internal tests link that one, so they share one copy of the core).
add_library(steadyhand_api_obj OBJECT
  src/api/api_common.cpp
  src/api/handle_registry.cpp
  src/api/api_tracker.cpp
  src/api/api_filter.cpp
  src/api/api_misc.cpp
  src/api/api_recording.cpp
  src/api/api_cube_task.cpp
)
# The layers the C shims call into: every library made of them links this list (the shared
# library, its static twin, the Unity package's library).
set(STEADYHAND_API_LAYERS steadyhand_core steadyhand_record steadyhand_output steadyhand_tasks
    CACHE INTERNAL "the layers under the C API")
target_link_libraries(steadyhand_api_obj PRIVATE ${STEADYHAND_API_LAYERS})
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
target_link_libraries(steadyhand PRIVATE ${STEADYHAND_API_LAYERS})
# Only the C API leaves the shared library (exports.map): the static parts linked into it (the
# core, the drivers, their C++ and template symbols) stay inside. A Windows DLL exports only
# SH_API anyway.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(steadyhand PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
  set_property(TARGET steadyhand APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
endif()
set_target_properties(steadyhand PROPERTIES
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(STEADYHAND_PYTHON_PACKAGE)
  # One file inside the Python package (python/src/steadyhand), found there by the glue.
  install(TARGETS steadyhand LIBRARY DESTINATION steadyhand COMPONENT python)
else()
  set_target_properties(steadyhand PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
steadyhand_self_contained(steadyhand)  # libstdc++/libgcc inside (cmake/SteadyhandSelfContained.cmake)
if(WIN32)
  # steadyhand.dll (what Unity's DllImport("steadyhand") and the .gdextension name), with the
  # import library libsteadyhand.dll.a beside it.
  set_target_properties(steadyhand PROPERTIES PREFIX "")
endif()

# Static twin for in-tree tools and white-box tests.
add_library(steadyhand_static STATIC $<TARGET_OBJECTS:steadyhand_api_obj>)
target_link_libraries(steadyhand_static PUBLIC ${STEADYHAND_API_LAYERS})
# Windows: what links the static twin calls the C API directly, not through dllimport.
target_compile_definitions(steadyhand_static INTERFACE SH_STATIC=1)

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
# The SDK archive (tools/package.sh) also holds libserialport beside the library (loaded with
# dlopen, found from the library's own folder and from bin/../lib), the documentation and the
# licences (docs/packaging.md).
steadyhand_install_serialport(lib libserialport.so.0 sdk)
if(STEADYHAND_PYTHON_PACKAGE)
  # The wheel: libserialport beside the library (found there by dlopen) and the licences.
  steadyhand_install_serialport(steadyhand libserialport.so python)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/licenses/ DESTINATION steadyhand/licenses COMPONENT python)
  install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/THIRDPARTY.md
          DESTINATION steadyhand/licenses COMPONENT python)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
              ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/THIRDPARTY.md
        DESTINATION share/doc/steadyhand COMPONENT sdk)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION share/doc/steadyhand/docs COMPONENT sdk)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/licenses/ DESTINATION share/doc/steadyhand/licenses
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
