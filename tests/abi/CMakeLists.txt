# Struct versioning, both ways (issue 15; steadyhand.h "struct_size", docs/abi.md "Growing a
# struct"): a "future" copy of the header with two fields appended to every growable struct,
# a library built from it, and one caller compiled against each header, each run against both
# libraries. Linux plain builds only (the caller loads the library with dlopen; under the
# sanitizers an uninstrumented caller cannot load an instrumented library).
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux" OR NOT STEADYHAND_SANITIZE STREQUAL "")
  message(STATUS "steadyhand: ABI version test off (Linux plain builds only)")
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(future_inc ${CMAKE_CURRENT_BINARY_DIR}/future/include)
set(future_header ${future_inc}/steadyhand/steadyhand.h)
add_custom_command(
  OUTPUT ${future_header}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${future_inc}/steadyhand
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/make_future_header.py
          ${PROJECT_SOURCE_DIR}/native/include/steadyhand/steadyhand.h ${future_header}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_future_header.py
          ${PROJECT_SOURCE_DIR}/native/include/steadyhand/steadyhand.h
  COMMENT "ABI test: the future header")
add_custom_target(steadyhand_abi_future_header DEPENDS ${future_header})

# The library's own sources (every layer and the shims), compiled once more with the future
# header in front; with the layers' definitions, include folders and outside libraries.
get_property(layers GLOBAL PROPERTY STEADYHAND_LAYER_TARGETS)
set(sources "")
set(core_defs "")
set(core_incs "")
set(core_libs "")
foreach(tgt ${layers} steadyhand_api_obj)
  get_target_property(srcs ${tgt} SOURCES)
  get_target_property(dir ${tgt} SOURCE_DIR)
  foreach(s IN LISTS srcs)
    if(NOT IS_ABSOLUTE "${s}")
      set(s "${dir}/${s}")
    endif()
    list(APPEND sources "${s}")
  endforeach()
  foreach(prop COMPILE_DEFINITIONS INCLUDE_DIRECTORIES LINK_LIBRARIES)
    get_target_property(v ${tgt} ${prop})
    if(v)
      if(prop STREQUAL "COMPILE_DEFINITIONS")
        list(APPEND core_defs ${v})
      elseif(prop STREQUAL "INCLUDE_DIRECTORIES")
        list(APPEND core_incs ${v})
      else()
        list(APPEND core_libs ${v})
      endif()
    endif()
  endforeach()
endforeach()
list(REMOVE_ITEM core_libs ${layers})  # their sources are in; only the outside libraries
list(REMOVE_DUPLICATES core_libs)
add_library(steadyhand_abi_future SHARED ${sources})
add_dependencies(steadyhand_abi_future steadyhand_abi_future_header)
target_include_directories(steadyhand_abi_future BEFORE PRIVATE ${future_inc})
target_include_directories(steadyhand_abi_future PRIVATE ${core_incs})
target_compile_definitions(steadyhand_abi_future PRIVATE ${core_defs} SH_BUILDING=1)
target_link_libraries(steadyhand_abi_future PRIVATE ${core_libs} nlohmann_json::nlohmann_json)
# The same file and SONAME as the real library, in a folder of its own: only the layouts differ.
set_target_properties(steadyhand_abi_future PROPERTIES
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  OUTPUT_NAME steadyhand LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/future/lib
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  # Only its layout matters here (and its debug information, for abidiff): build it quickly.
  target_compile_options(steadyhand_abi_future PRIVATE -O0)
endif()
target_link_options(steadyhand_abi_future PRIVATE
  "LINKER:--version-script=${PROJECT_SOURCE_DIR}/native/exports.map")

# One caller per header.
add_executable(abi_caller_today abi_caller.c)
target_include_directories(abi_caller_today PRIVATE
  ${PROJECT_SOURCE_DIR}/native/include ${PROJECT_BINARY_DIR}/generated/include)
add_executable(abi_caller_future abi_caller.c)
add_dependencies(abi_caller_future steadyhand_abi_future_header)
target_include_directories(abi_caller_future BEFORE PRIVATE ${future_inc})
target_include_directories(abi_caller_future PRIVATE ${PROJECT_BINARY_DIR}/generated/include)
foreach(c abi_caller_today abi_caller_future)
  set_target_properties(${c} PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
  target_compile_definitions(${c} PRIVATE _POSIX_C_SOURCE=200809L)
  target_compile_options(${c} PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(${c} PRIVATE ${CMAKE_DL_LIBS})
endforeach()

foreach(caller today future)
  foreach(lib today future)
    if(lib STREQUAL "today")
      set(path $<TARGET_FILE:steadyhand>)
    else()
      set(path $<TARGET_FILE:steadyhand_abi_future>)
    endif()
    add_test(NAME abi_versions.${caller}_caller_${lib}_library
             COMMAND abi_caller_${caller} ${path} ${caller}-caller/${lib}-library)
    set_tests_properties(abi_versions.${caller}_caller_${lib}_library PROPERTIES
      LABELS robustness TIMEOUT 60)
  endforeach()
endforeach()

# The generator itself: it must grow every growable struct, or the test above proves less.
add_test(NAME abi_versions.future_header_grows_every_struct
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/make_future_header.py
                 ${PROJECT_SOURCE_DIR}/native/include/steadyhand/steadyhand.h
                 ${CMAKE_CURRENT_BINARY_DIR}/future_check.h)
set_tests_properties(abi_versions.future_header_grows_every_struct PROPERTIES
  LABELS robustness PASS_REGULAR_EXPRESSION "grew sh_tracker_desc, sh_channel_info, sh_channel_state, sh_channel_statistics, sh_source_status, sh_serial_port_info, sh_filter_params, sh_filter_state, sh_recording_status, sh_recording_info, sh_output_status, sh_cube_task_desc, sh_cube_task_state, sh_cube_trial, sh_cube_summary")

# The exports and the ABI baseline (docs/abi.md "ABI check").
set(header_dir ${PROJECT_SOURCE_DIR}/native/include/steadyhand)
set(baseline ${PROJECT_SOURCE_DIR}/native/abi/steadyhand-${PROJECT_VERSION}.abi)
add_test(NAME abi_check.exports_are_the_c_api
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_abi.py exports
                 $<TARGET_FILE:steadyhand> ${header_dir}/steadyhand.h)
set_tests_properties(abi_check.exports_are_the_c_api PROPERTIES LABELS robustness TIMEOUT 120)
# abidiff compares types only from debug information: without it (Release, MinSizeRel) it sees
# the symbols alone and would pass any layout change, so the two checks need a -g build.
if(NOT CMAKE_BUILD_TYPE MATCHES "^(Debug|RelWithDebInfo)$")
  message(STATUS "steadyhand: the abidiff checks need debug information (Debug or "
                 "RelWithDebInfo); off in this ${CMAKE_BUILD_TYPE} build")
  return()
endif()
add_test(NAME abi_check.matches_the_baseline
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_abi.py baseline
                 $<TARGET_FILE:steadyhand> ${header_dir} ${baseline})
add_test(NAME abi_check.reports_a_grown_struct
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_abi.py detects
                 $<TARGET_FILE:steadyhand_abi_future> ${future_inc}/steadyhand ${baseline})
set_tests_properties(abi_check.matches_the_baseline abi_check.reports_a_grown_struct
                     PROPERTIES LABELS robustness TIMEOUT 120)
