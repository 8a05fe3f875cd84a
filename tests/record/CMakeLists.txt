# Recording and replay (issue 5): the format (CRC, framing, damage), live vs replay bit for
# bit, re-filtering, calibration, errors; the CLI (export, kill -9 of a recording process).
steadyhand_gtest(record_format_tests SOURCES test_record_format.cpp record_helpers.cpp
                 LIBS steadyhand_static nlohmann_json::nlohmann_json LABELS record robustness TIMEOUT 120)
steadyhand_gtest(record_replay_tests SOURCES test_record_replay.cpp record_helpers.cpp
                 LIBS steadyhand_static nlohmann_json::nlohmann_json LABELS record robustness TIMEOUT 120)
steadyhand_gtest(record_cli_tests SOURCES test_record_cli.cpp record_helpers.cpp
                 LIBS steadyhand_static nlohmann_json::nlohmann_json LABELS record robustness TIMEOUT 120)
add_dependencies(record_cli_tests steadyhand_cli)
# The reader of the C API (sh_recording_*): what the Python package and analysis tools read.
steadyhand_gtest(record_reader_api_tests SOURCES test_recording_reader_api.cpp record_helpers.cpp
                 LIBS steadyhand_static nlohmann_json::nlohmann_json LABELS record robustness TIMEOUT 120)
# Recording faults on real file systems (full, read-only) in a private mount namespace.
steadyhand_gtest(record_faults_tests SOURCES test_record_faults.cpp record_helpers.cpp
                 LIBS steadyhand_static nlohmann_json::nlohmann_json LABELS record robustness TIMEOUT 120)

# Faults across drivers while a recording runs (the hardening issue): the Yost emulator on
# pseudo-terminals and the NatNet emulator on 127.0.0.1 feed one recording tracker.
if(STEADYHAND_WITH_YOST AND STEADYHAND_WITH_NATNET)
  steadyhand_gtest(record_faults_while_recording_tests
    SOURCES test_record_faults_while_recording.cpp
    LIBS steadyhand_static steadyhand_yost_emulator steadyhand_natnet_glove_scene
    LABELS robustness
    TIMEOUT 120)
  target_include_directories(record_faults_while_recording_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/drivers/yost)
endif()
