# Recording and replay (issue 5): the format (CRC, framing, damage), live vs replay bit for
# bit, re-filtering, calibration, errors; the CLI (export, kill -9 of a recording process).
steadyhand_gtest(record_format_test SOURCES record_format_test.cpp record_test_util.cpp
                 LIBS steadyhand_static nlohmann_json::nlohmann_json LABELS record robustness TIMEOUT 120)
steadyhand_gtest(record_replay_test SOURCES record_replay_test.cpp record_test_util.cpp
                 LIBS steadyhand_static nlohmann_json::nlohmann_json LABELS record robustness TIMEOUT 120)
steadyhand_gtest(record_cli_test SOURCES record_cli_test.cpp record_test_util.cpp
                 LIBS steadyhand_static nlohmann_json::nlohmann_json LABELS record robustness TIMEOUT 120)
add_dependencies(record_cli_test steadyhand_cli)
# Recording faults on real file systems (full, read-only) in a private mount namespace.
steadyhand_gtest(record_fault_test SOURCES record_fault_test.cpp record_test_util.cpp
                 LIBS steadyhand_static nlohmann_json::nlohmann_json LABELS record robustness TIMEOUT 120)
