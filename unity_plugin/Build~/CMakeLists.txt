# The Unity package (UPM). This file is in Build~ because Unity imports every file of a package
# folder except hidden ones (names ending in "~" or starting with "."): a CMakeLists.txt at the
# package root would be imported as a text asset. The root CMakeLists.txt adds this folder with
# the binary folder <build>/unity_plugin. What CMake does here:
#  - links libsteadyhand.so once more for the package (same objects as the public library, but
#    with RPATH $ORIGIN and no version suffix, so Unity finds it and its libserialport beside it);
#  - install component "unity": copies it (and libserialport's .so, LGPL, as its own library)
#    into Runtime/Plugins/Linux/x86_64/ of this folder (binaries are gitignored, .meta committed):
#      cmake --install <build> --component unity
#  - target "unity_package": a UPM tarball with the binaries inside ("Add package from tarball"):
#      cmake --build <build> --target unity_package   ->  <build>/unity_plugin/com.steadyhand.tracking-X.Y.Z.tgz
# The C# tests are in tests/bindings/csharp.

# The package folder (this file's parent).
get_filename_component(_package_dir "${CMAKE_CURRENT_SOURCE_DIR}" DIRECTORY)

if(STEADYHAND_SANITIZE)
  message(STATUS "steadyhand: Unity package binaries not built in a sanitizer build "
                 "(STEADYHAND_SANITIZE=${STEADYHAND_SANITIZE}); use a plain build for the package")
  return()
endif()
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux" OR NOT CMAKE_SIZEOF_VOID_P EQUAL 8)
  message(STATUS "steadyhand: Unity package binaries are declared for Linux x86_64 only; skipped")
  return()
endif()

add_library(steadyhand_unity SHARED $<TARGET_OBJECTS:steadyhand_api_obj>)
target_link_libraries(steadyhand_unity PRIVATE steadyhand_core)
set_target_properties(steadyhand_unity PROPERTIES
  OUTPUT_NAME steadyhand
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/Plugins/Linux/x86_64
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  BUILD_RPATH "$ORIGIN" INSTALL_RPATH "$ORIGIN" BUILD_WITH_INSTALL_RPATH ON)

set(_unity_libs $<TARGET_FILE:steadyhand_unity>)
set(_serial_file "")
set(_serial_name "")
if(STEADYHAND_WITH_YOST AND SERIALPORT_LINK_LIBRARIES)
  list(GET SERIALPORT_LINK_LIBRARIES 0 _serial_link)
  get_filename_component(_serial_file "${_serial_link}" REALPATH)
  # libsteadyhand's DT_NEEDED is libserialport's SONAME: libserialport.so.<major>.
  get_filename_component(_serial_base "${_serial_file}" NAME)
  string(REGEX REPLACE "^(libserialport\\.so\\.[0-9]+).*$" "\\1" _serial_name "${_serial_base}")
endif()

set(_plugin_dir ${_package_dir}/Runtime/Plugins/Linux/x86_64)
install(FILES $<TARGET_FILE:steadyhand_unity> DESTINATION ${_plugin_dir} COMPONENT unity
        EXCLUDE_FROM_ALL)
if(_serial_file)
  install(FILES ${_serial_file} DESTINATION ${_plugin_dir} RENAME ${_serial_name} COMPONENT unity
          EXCLUDE_FROM_ALL)
endif()

set(STEADYHAND_UNITY_TARBALL
    ${CMAKE_CURRENT_BINARY_DIR}/com.steadyhand.tracking-${PROJECT_VERSION}.tgz)
set(_pack_args
  -DPACKAGE_DIR=${_package_dir}
  -DSTAGE_DIR=${CMAKE_CURRENT_BINARY_DIR}/stage
  -DTARBALL=${STEADYHAND_UNITY_TARBALL}
  -DVERSION=${PROJECT_VERSION}
  -DSTEADYHAND_LIB=$<TARGET_FILE:steadyhand_unity>
  -DSERIAL_LIB=${_serial_file}
  -DSERIAL_NAME=${_serial_name})
add_custom_target(unity_package
  COMMAND ${CMAKE_COMMAND} ${_pack_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/pack.cmake
  DEPENDS steadyhand_unity
  BYPRODUCTS ${STEADYHAND_UNITY_TARBALL}
  COMMENT "Unity package tarball ${STEADYHAND_UNITY_TARBALL}"
  VERBATIM)

if(STEADYHAND_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    # Packs into a test-only folder, then checks the tarball: UPM layout, JSON, .meta files,
    # binaries present, libsteadyhand's RPATH and its libserialport beside it.
    set(_test_tgz ${CMAKE_CURRENT_BINARY_DIR}/test-pack/com.steadyhand.tracking-${PROJECT_VERSION}.tgz)
    add_test(NAME unity_package_tarball
      COMMAND ${CMAKE_COMMAND} -DPACKAGE_DIR=${_package_dir}
              -DSTAGE_DIR=${CMAKE_CURRENT_BINARY_DIR}/test-pack/stage -DTARBALL=${_test_tgz}
              -DVERSION=${PROJECT_VERSION} -DSTEADYHAND_LIB=$<TARGET_FILE:steadyhand_unity>
              -DSERIAL_LIB=${_serial_file} -DSERIAL_NAME=${_serial_name}
              -DPYTHON=${Python3_EXECUTABLE}
              -DCHECKER=${PROJECT_SOURCE_DIR}/tests/bindings/csharp/check_unity_package.py
              -P ${CMAKE_CURRENT_SOURCE_DIR}/pack.cmake)
    set_tests_properties(unity_package_tarball PROPERTIES TIMEOUT 60 LABELS "bindings;unity")
  endif()
endif()
