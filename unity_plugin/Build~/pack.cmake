# Builds the UPM tarball: <TARBALL> holds package/ = this package folder (without Build~ and
# without any binaries already in Runtime/Plugins) + the freshly built binaries.
# Run by the unity_package target and by the unity_package_tarball test (which then also runs
# CHECKER on the tarball).  Variables: PACKAGE_DIR STAGE_DIR TARBALL VERSION STEADYHAND_LIB
# [SERIAL_LIB SERIAL_NAME] [PYTHON CHECKER].
foreach(v PACKAGE_DIR STAGE_DIR TARBALL VERSION STEADYHAND_LIB)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "pack.cmake: ${v} is not set")
  endif()
endforeach()
if(NOT EXISTS "${STEADYHAND_LIB}")
  message(FATAL_ERROR "pack.cmake: ${STEADYHAND_LIB} does not exist (build steadyhand_unity first)")
endif()

set(root "${STAGE_DIR}/package")
file(REMOVE_RECURSE "${STAGE_DIR}")
file(MAKE_DIRECTORY "${root}")
file(GLOB entries RELATIVE "${PACKAGE_DIR}" "${PACKAGE_DIR}/*")
foreach(e ${entries})
  if(e STREQUAL "Build~" OR e MATCHES "^\\.")
    continue()
  endif()
  file(COPY "${PACKAGE_DIR}/${e}" DESTINATION "${root}"
       PATTERN "*.so" EXCLUDE PATTERN "*.so.*[0-9]" EXCLUDE)
endforeach()

set(plugins "${root}/Runtime/Plugins/Linux/x86_64")
file(MAKE_DIRECTORY "${plugins}")
file(COPY_FILE "${STEADYHAND_LIB}" "${plugins}/libsteadyhand.so")
if(SERIAL_LIB)
  file(COPY_FILE "${SERIAL_LIB}" "${plugins}/${SERIAL_NAME}")
else()
  # A build without the Yost driver (STEADYHAND_WITH_YOST=OFF) ships no libserialport: no
  # importer settings for it either.
  file(GLOB serial_metas "${plugins}/libserialport*.meta")
  if(serial_metas)
    file(REMOVE ${serial_metas})
  endif()
endif()

get_filename_component(out_dir "${TARBALL}" DIRECTORY)
file(MAKE_DIRECTORY "${out_dir}")
execute_process(COMMAND "${CMAKE_COMMAND}" -E tar czf "${TARBALL}" package
                WORKING_DIRECTORY "${STAGE_DIR}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pack.cmake: tar failed (${rc})")
endif()
message(STATUS "Unity package: ${TARBALL}")

if(CHECKER)
  execute_process(COMMAND "${PYTHON}" "${CHECKER}" --package "${PACKAGE_DIR}" --version "${VERSION}"
                          --tarball "${TARBALL}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pack.cmake: the tarball check failed")
  endif()
endif()
