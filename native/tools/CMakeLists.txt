# The `steadyhand` command-line tool. Each command lives in its own file; the table is in
# main.cpp (commands.hpp declares them). Driver folders add their commands below.
add_executable(steadyhand_cli
  main.cpp
  cli_args.cpp
  cmd_stream.cpp
  cmd_serve.cpp
)
set_target_properties(steadyhand_cli PROPERTIES OUTPUT_NAME steadyhand)
target_include_directories(steadyhand_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(steadyhand_cli PRIVATE steadyhand_static)
steadyhand_warnings(steadyhand_cli)
steadyhand_self_contained(steadyhand_cli)
add_subdirectory(yost)  # its commands only with STEADYHAND_WITH_YOST
if(STEADYHAND_WITH_NATNET)
  add_subdirectory(natnet)
endif()
add_subdirectory(record)
add_subdirectory(experiments)
install(TARGETS steadyhand_cli RUNTIME DESTINATION bin COMPONENT sdk)  # in the SDK archive
