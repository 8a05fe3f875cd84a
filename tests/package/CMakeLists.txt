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
