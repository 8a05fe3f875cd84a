# NatNet emulator (a library usable in-process by tests and benchmarks) and the CLI commands
# `emulate natnet` and `decode natnet` (issue 4).
#
# steadyhand_natnet_emulator: the server with its own encoder; depends only on the UDP
# wrapper of the protocol library, never on the client's parser or encoder.
add_library(steadyhand_natnet_emulator STATIC
  natnet_server_encoder.cpp
  natnet_emulator.cpp
)
target_include_directories(steadyhand_natnet_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(steadyhand_natnet_emulator PUBLIC steadyhand_natnet_proto Threads::Threads)
steadyhand_warnings(steadyhand_natnet_emulator)

# The simulator-driven scene (wrist trajectory of the glove model).
add_library(steadyhand_natnet_glove_scene STATIC natnet_glove_scene.cpp)
target_link_libraries(steadyhand_natnet_glove_scene PUBLIC steadyhand_natnet_emulator steadyhand_core)
steadyhand_warnings(steadyhand_natnet_glove_scene)

target_sources(steadyhand_cli PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/cmd_emulate_natnet.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cmd_decode_natnet.cpp)
target_link_libraries(steadyhand_cli PRIVATE steadyhand_natnet_glove_scene nlohmann_json::nlohmann_json)
target_compile_definitions(steadyhand_cli PRIVATE SH_CLI_WITH_NATNET=1)
