# The Godot addon without Godot: a fake engine loads the installed extension like Godot does;
# the addon's files are checked after install; every .gd parses and lints with gdtoolkit 4.
include(${PROJECT_SOURCE_DIR}/godot_plugin/cmake/SteadyhandGodotHeader.cmake)
if(NOT STEADYHAND_GODOT_HEADER_FOUND)
  message(STATUS "steadyhand: Godot binding tests skipped (no gdextension_interface.h; run "
                 "tools/fetch-godot-header.sh)")
  return()
endif()

set(SH_GODOT_PROJECT ${CMAKE_CURRENT_BINARY_DIR}/project)

# Install the addon into a scratch Godot project folder (what a user does with --prefix).
add_test(NAME godot_addon_install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --component godot --prefix ${SH_GODOT_PROJECT})
set_tests_properties(godot_addon_install PROPERTIES FIXTURES_SETUP godot_addon)

add_executable(godot_host_tests test_gdextension_host.cpp fake_godot.cpp)
target_include_directories(godot_host_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(godot_host_tests SYSTEM PRIVATE ${STEADYHAND_GODOT_HEADER_DIR})
target_link_libraries(godot_host_tests PRIVATE GTest::gtest_main steadyhand::steadyhand ${CMAKE_DL_LIBS})
steadyhand_warnings(godot_host_tests)
add_dependencies(godot_host_tests steadyhand_godot)
gtest_discover_tests(godot_host_tests DISCOVERY_TIMEOUT 60 PROPERTIES
  TIMEOUT 120 LABELS godot FIXTURES_REQUIRED godot_addon
  ENVIRONMENT "STEADYHAND_GODOT_ADDON=${SH_GODOT_PROJECT}/addons/steadyhand")

find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME godot_addon_files
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_addon.py
            ${SH_GODOT_PROJECT}/addons/steadyhand ${PROJECT_VERSION})
  set_tests_properties(godot_addon_files PROPERTIES FIXTURES_REQUIRED godot_addon LABELS godot)
  # The pinned method bind hashes against Godot's extension_api.json (4.3, 4.4; 4.2 has no
  # XRHandTracker), beside the headers that tools/fetch-godot-header.sh fetched.
  add_test(NAME godot_xr_method_hashes
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_xr_hashes.py
            ${PROJECT_SOURCE_DIR}/godot_plugin/src/godot_xr.hpp
            ${CMAKE_CURRENT_SOURCE_DIR}/fake_godot.cpp
            ${STEADYHAND_GODOT_HEADER_DIR}/../4.2/extension_api.json
            ${STEADYHAND_GODOT_HEADER_DIR}/extension_api.json
            ${STEADYHAND_GODOT_HEADER_DIR}/../4.4/extension_api.json)
  set_tests_properties(godot_xr_method_hashes PROPERTIES LABELS godot)
  add_test(NAME godot_gdscript_lint
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gdlint.sh ${CMAKE_CURRENT_BINARY_DIR}/gdtoolkit-venv
            ${PROJECT_SOURCE_DIR}/godot_plugin/addons/steadyhand)
  set_tests_properties(godot_gdscript_lint PROPERTIES LABELS godot TIMEOUT 300 SKIP_RETURN_CODE 77
                       ENVIRONMENT "Python3_EXECUTABLE=${Python3_EXECUTABLE}")
else()
  message(STATUS "steadyhand: Godot addon file checks and GDScript lint skipped (no python3)")
endif()
