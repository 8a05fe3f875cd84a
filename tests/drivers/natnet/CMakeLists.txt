# NatNet driver, emulator and CLI tests (issue 4). Every executable is discovered per test
# case; CTest sets STEADYHAND_TEST_DATA (golden vectors) and STEADYHAND_CLI.

# Pure protocol code: parser + client encoder + clock alignment (no core needed).
steadyhand_gtest(natnet_proto_tests
  SOURCES test_natnet_proto.cpp natnet_golden.cpp
  LIBS steadyhand_natnet_proto
  LABELS natnet robustness TIMEOUT 120)
# The robustness ledger header (tests/common/robustness_log.hpp) includes the public header;
# only its include path is needed (nothing of the library is linked).
target_include_directories(natnet_proto_tests PRIVATE
  $<TARGET_PROPERTY:steadyhand,INTERFACE_INCLUDE_DIRECTORIES>)

# The emulator's own encoder and its loopback behaviour through raw sockets.
steadyhand_gtest(natnet_emulator_tests
  SOURCES test_natnet_emulator.cpp natnet_golden.cpp
  LIBS steadyhand_natnet_emulator
  LABELS natnet TIMEOUT 120)

# The driver through a test SourceContext against the emulator (unicast on 127.0.0.1, and
# multicast inside a private network namespace).
steadyhand_gtest(natnet_driver_tests
  SOURCES test_natnet_driver.cpp natnet_golden.cpp natnet_helpers.cpp
  LIBS steadyhand_core steadyhand_natnet_emulator
  LABELS natnet robustness TIMEOUT 120)

# The public C API: sh_tracker_add_source("natnet://...") against the simulator-driven emulator.
steadyhand_gtest(natnet_api_tests
  SOURCES test_natnet_api.cpp
  LIBS steadyhand_static steadyhand_natnet_glove_scene
  LABELS natnet robustness TIMEOUT 120)

# The command-line tool: decode natnet on the golden files, emulate natnet as a process.
steadyhand_gtest(natnet_cli_tests
  SOURCES test_natnet_cli.cpp natnet_golden.cpp
  LIBS steadyhand_natnet_proto nlohmann_json::nlohmann_json
  LABELS natnet TIMEOUT 120)
add_dependencies(natnet_cli_tests steadyhand_cli)
target_compile_definitions(natnet_cli_tests PRIVATE NATNET_TEST_CLI_PATH="$<TARGET_FILE:steadyhand_cli>")

# Position in the hand: the optical wrist and the simulated IMUs in one tracker (wrist and
# fingertips placed by the marker, time matching, occlusion and loss, heading alignment).
steadyhand_gtest(natnet_hand_tests
  SOURCES test_natnet_hand.cpp
  LIBS steadyhand_static steadyhand_natnet_glove_scene
  LABELS natnet TIMEOUT 120)
