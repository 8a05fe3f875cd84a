# The Yost 3-Space emulator (a library for in-process tests) and the CLI commands list,
# probe and emulate yost (issue 3).
if(NOT STEADYHAND_WITH_YOST)
  return()
endif()

if(WIN32)
  # No pseudo-terminals: no emulator; `list` from the registry (docs/windows.md).
  target_sources(steadyhand_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_yost.cpp
                                        ${CMAKE_CURRENT_SOURCE_DIR}/cmd_list.cpp
                                        ${CMAKE_CURRENT_SOURCE_DIR}/cmd_yost_win32.cpp)
  target_compile_definitions(steadyhand_cli PRIVATE SH_CLI_WITH_YOST=1)
  return()
endif()

add_library(steadyhand_yost_emulator STATIC yost_emulator.cpp)
target_include_directories(steadyhand_yost_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Only the glove model (and Eigen) from the core; never the driver's codec.
target_link_libraries(steadyhand_yost_emulator PUBLIC steadyhand_core Threads::Threads)
steadyhand_warnings(steadyhand_yost_emulator)

target_sources(steadyhand_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_yost.cpp
                                      ${CMAKE_CURRENT_SOURCE_DIR}/cmd_list.cpp)
target_link_libraries(steadyhand_cli PRIVATE steadyhand_yost_emulator)  # libserialport: dlopen
target_compile_definitions(steadyhand_cli PRIVATE SH_CLI_WITH_YOST=1)
