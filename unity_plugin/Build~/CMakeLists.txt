# The Unity package (UPM). This file is in Build~ because Unity imports every file of a package
# folder except hidden ones (names ending in "~" or starting with "."): a CMakeLists.txt at the
# package root would be imported as a text asset. The root CMakeLists.txt adds this folder with
# the binary folder <build>/unity_plugin. What CMake does here:
#  - links libsteadyhand.so once more for the package (the same objects as the public library,
#    with no version suffix: Unity's importer knows plugins by their extension, and the C# side
#    imports "steadyhand"); libstdc++/libgcc inside, only the C API exported;
#  - install component "unity": the binaries as the package holds them, relative to the prefix
#    (Runtime/Plugins/Linux/x86_64/: libsteadyhand.so and libserialport.so, which it loads with
#    dlopen from its own folder):  cmake --install <build> --component unity --prefix STAGE
# The tarball with both platforms' binaries and their importer metas (plugin_metas.py, golden
# copies in golden_metas/) is made by tools/package.sh; no binary and no plugin meta is in git.
# The C# tests are in tests/bindings/csharp; the artifact tests in tests/package.

if(STEADYHAND_SANITIZE)
  message(STATUS "steadyhand: Unity package binaries not built in a sanitizer build "
                 "(STEADYHAND_SANITIZE=${STEADYHAND_SANITIZE}); use a plain build for the package")
  return()
endif()
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux" OR NOT CMAKE_SIZEOF_VOID_P EQUAL 8)
  message(STATUS "steadyhand: Unity package binaries are declared for Linux x86_64 here; "
                 "skipped (a Windows build installs its DLL through the sdk component)")
  return()
endif()

add_library(steadyhand_unity SHARED $<TARGET_OBJECTS:steadyhand_api_obj>)
target_link_libraries(steadyhand_unity PRIVATE ${STEADYHAND_API_LAYERS})
set_target_properties(steadyhand_unity PROPERTIES
  OUTPUT_NAME steadyhand
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/Plugins/Linux/x86_64
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(steadyhand_unity PRIVATE
  "LINKER:--version-script=${PROJECT_SOURCE_DIR}/native/exports.map")
set_property(TARGET steadyhand_unity APPEND PROPERTY LINK_DEPENDS
             ${PROJECT_SOURCE_DIR}/native/exports.map)
steadyhand_self_contained(steadyhand_unity)

set(_plugin_dir Runtime/Plugins/Linux/x86_64)
install(FILES $<TARGET_FILE:steadyhand_unity> DESTINATION ${_plugin_dir} COMPONENT unity
        EXCLUDE_FROM_ALL)
steadyhand_install_serialport(${_plugin_dir} libserialport.so unity EXCLUDE_FROM_ALL)

if(STEADYHAND_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    # The generated plugin metas of every platform equal the committed golden copies.
    add_test(NAME unity_plugin_metas_match_goldens
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/plugin_metas.py --check)
    set_tests_properties(unity_plugin_metas_match_goldens PROPERTIES TIMEOUT 30
                         LABELS "bindings;unity;package")
  endif()
endif()
