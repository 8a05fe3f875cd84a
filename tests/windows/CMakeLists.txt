# The Windows build's tests, run under Wine by CTest (the windows-cross preset's emulator,
# tools/wine-run.sh), and by tools/test.sh as its "windows-cross" stage. docs/windows.md lists
# what each covers. Each GoogleTest program is one CTest test: a Wine process start costs about
# a second, so one per test case would cost minutes.
set(SH_TESTS ${PROJECT_SOURCE_DIR}/tests)
set(STEADYHAND_LINUX_CLI "" CACHE FILEPATH
    "The Linux steadyhand tool (a dev build) whose emulators the Wine driver tests talk to")
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(GET CMAKE_CROSSCOMPILING_EMULATOR -1 sh_wine_prefix)  # "...;--prefix;DIR"
else()
  set(sh_wine_prefix ${PROJECT_BINARY_DIR}/wine)
endif()
# A Linux path as Wine's Windows programs see it (drive Z: is the Linux root).
function(sh_wine_path out path)
  string(REPLACE "/" "\\\\" p "${path}")
  set(${out} "Z:${p}" PARENT_SCOPE)
endfunction()

function(sh_windows_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${SH_TESTS})
  steadyhand_warnings(${name})
  add_test(NAME windows.${name} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(windows.${name} PROPERTIES TIMEOUT 300 LABELS windows)
endfunction()

# (a) The core of the API tests through the DLL: lifecycle, the standalone filter and its batch
# form (shared with the Linux suite), recording + replay, calibration files, misuse, threads.
sh_windows_gtest(api_tests
  SOURCES ${SH_TESTS}/api/test_lifecycle.cpp ${SH_TESTS}/api/test_standalone_filter.cpp
          ${SH_TESTS}/api/test_filter_batch.cpp test_windows_api.cpp
  LIBS steadyhand::steadyhand)
# The sim: source (shared with the Linux suite), on the static library's internals.
sh_windows_gtest(sim_tests SOURCES ${SH_TESTS}/drivers/sim/test_sim_source.cpp
                 LIBS steadyhand_static)

# (b, c) The Yost driver on a Wine COM port linked to the Linux emulator's pty, the NatNet
# client against the Linux emulator on 127.0.0.1.
sh_windows_gtest(drivers_tests SOURCES test_windows_drivers.cpp LIBS steadyhand::steadyhand)
set(sh_state ${CMAKE_CURRENT_BINARY_DIR}/emulators.txt)
sh_wine_path(sh_state_win ${sh_state})
add_test(NAME windows.linux_emulators_start
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/linux_emulators.sh start
                 "${STEADYHAND_LINUX_CLI}" ${sh_wine_prefix} 7 ${sh_state})
add_test(NAME windows.linux_emulators_stop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/linux_emulators.sh stop ${sh_state})
set_tests_properties(windows.linux_emulators_start PROPERTIES FIXTURES_SETUP linux_emulators
                     TIMEOUT 120 LABELS windows)
set_tests_properties(windows.linux_emulators_stop PROPERTIES FIXTURES_CLEANUP linux_emulators
                     TIMEOUT 60 LABELS windows)
set_tests_properties(windows.drivers_tests PROPERTIES FIXTURES_REQUIRED linux_emulators
                     ENVIRONMENT "STEADYHAND_WINE_EMULATORS=${sh_state_win}")

# (d) A C program: every sh_* function of the header is exported by steadyhand.dll, and every
# sh_get_struct_size equals the Linux value (tests/api/abi_layout.h).
file(READ ${PROJECT_SOURCE_DIR}/native/include/steadyhand/steadyhand.h sh_header)
string(REGEX MATCHALL "SH_API[^;(]*SH_CALL[ \t\r\n]+sh_[a-z0-9_]+[ \t]*\\(" sh_decls "${sh_header}")
set(sh_exports "")
foreach(d ${sh_decls})
  string(REGEX REPLACE ".*SH_CALL[ \t\r\n]+(sh_[a-z0-9_]+).*" "\\1" n "${d}")
  string(APPEND sh_exports "SH_EXPORT(${n})\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/sh_exports.inc.tmp "${sh_exports}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/sh_exports.inc.tmp
               ${CMAKE_CURRENT_BINARY_DIR}/generated/sh_exports.inc COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/native/include/steadyhand/steadyhand.h)
add_executable(check_exports check_exports.c)
target_include_directories(check_exports PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${SH_TESTS}
  $<TARGET_PROPERTY:steadyhand,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(check_exports PRIVATE -std=c99 -Wall -Wextra -Werror)
add_dependencies(check_exports steadyhand)
add_test(NAME windows.dll_exports_and_struct_sizes COMMAND check_exports steadyhand.dll)
set_tests_properties(windows.dll_exports_and_struct_sizes PROPERTIES TIMEOUT 120 LABELS windows)

# Each shipped binary imports Windows system DLLs only (runs on Linux: objdump).
set(sh_objdump ${CMAKE_OBJDUMP})
add_test(NAME windows.dll_imports.steadyhand.dll
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_dll_imports.sh ${sh_objdump} $<TARGET_FILE:steadyhand>)
set(sh_import_tests windows.dll_imports.steadyhand.dll)
if(TARGET steadyhand_cli)
  add_test(NAME windows.dll_imports.steadyhand.exe
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_dll_imports.sh ${sh_objdump} $<TARGET_FILE:steadyhand_cli>)
  list(APPEND sh_import_tests windows.dll_imports.steadyhand.exe)
endif()

# (e) The Godot fake host built for Windows loads the installed steadyhand_godot.dll.
include(${PROJECT_SOURCE_DIR}/godot_plugin/cmake/SteadyhandGodotHeader.cmake)
if(STEADYHAND_GODOT_HEADER_FOUND)  # the addon (godot_plugin/) is configured after this folder
  add_test(NAME windows.dll_imports.steadyhand_godot.dll
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_dll_imports.sh ${sh_objdump}
                   $<TARGET_FILE:steadyhand_godot> steadyhand.dll)
  list(APPEND sh_import_tests windows.dll_imports.steadyhand_godot.dll)
  set(sh_godot_project ${CMAKE_CURRENT_BINARY_DIR}/godot_project)
  add_test(NAME windows.godot_addon_install
    COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --component godot --prefix ${sh_godot_project})
  set_tests_properties(windows.godot_addon_install PROPERTIES FIXTURES_SETUP windows_godot_addon
                       LABELS windows)
  sh_windows_gtest(godot_host_tests
    SOURCES ${SH_TESTS}/bindings/godot/test_gdextension_host.cpp ${SH_TESTS}/bindings/godot/fake_godot.cpp
    LIBS steadyhand::steadyhand)
  target_include_directories(godot_host_tests SYSTEM PRIVATE ${STEADYHAND_GODOT_HEADER_DIR})
  add_dependencies(godot_host_tests steadyhand_godot)
  sh_wine_path(sh_addon_win ${sh_godot_project}/addons/steadyhand)
  set_tests_properties(windows.godot_host_tests PROPERTIES FIXTURES_REQUIRED windows_godot_addon
                       ENVIRONMENT "STEADYHAND_GODOT_ADDON=${sh_addon_win}")
else()
  message(STATUS "steadyhand: Windows Godot host test skipped (no Godot header)")
endif()
set_tests_properties(${sh_import_tests} PROPERTIES TIMEOUT 60 LABELS windows)

# The Wine half of the release-artifact check (tests/package/check_artifacts.py): loads a DLL
# from an unpacked artifact as an engine would.
add_executable(sh_load_dll load_dll.c)
set_target_properties(sh_load_dll PROPERTIES C_STANDARD 99)
get_filename_component(sh_linux_build "${STEADYHAND_LINUX_CLI}" DIRECTORY)  # .../native/tools
get_filename_component(sh_linux_build "${sh_linux_build}/../.." ABSOLUTE)
add_test(NAME windows.artifacts_open_under_wine
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/artifacts_under_wine.sh ${PROJECT_SOURCE_DIR}
          ${sh_linux_build} ${PROJECT_BINARY_DIR} ${PROJECT_VERSION}
          ${CMAKE_CURRENT_BINARY_DIR}/artifacts $<TARGET_FILE:sh_load_dll> ${sh_wine_prefix})
set_tests_properties(windows.artifacts_open_under_wine PROPERTIES TIMEOUT 300 LABELS windows
                     PASS_REGULAR_EXPRESSION "artifact\\(s\\) opened, 0 problem\\(s\\)")
