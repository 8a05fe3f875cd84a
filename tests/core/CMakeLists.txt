# The core: its pure parts (the optical time matching); the tracker on the simulated glove (the
# paper's static test, moving scenarios with bounds and deliberately broken filters that must
# fail them); the command line's stream; the stress test.
steadyhand_gtest(core_tests
  SOURCES test_optical_match.cpp test_pose_store.cpp test_channel_statistics.cpp
  LIBS steadyhand_static)
steadyhand_gtest(tracker_sim_tests
  SOURCES test_tracker_sim.cpp test_moving_scenarios.cpp test_static_paper.cpp
  LIBS steadyhand_static steadyhand_test_faulty_filter
  TIMEOUT 600)
add_test(NAME cli_stream_sim
  COMMAND $<TARGET_FILE:steadyhand_cli> stream --duration 1.5 --rate 5 sim:?motion=flex)
set_tests_properties(cli_stream_sim PROPERTIES
  PASS_REGULAR_EXPRESSION "right index_intermediate [-0-9.]+ [-0-9.]+ [-0-9.]+ .* OPT[-t]"
  TIMEOUT 60)
add_test(NAME cli_stream_bad_uri COMMAND $<TARGET_FILE:steadyhand_cli> stream sim:?colour=red)
set_tests_properties(cli_stream_bad_uri PROPERTIES WILL_FAIL ON TIMEOUT 30)

# Stress: pose readers at high rate on several threads while sources are added, started,
# stopped, unplugged (the Yost emulator) and removed; then the tracker is destroyed.
if(STEADYHAND_WITH_YOST)
  steadyhand_gtest(stress_tests
    SOURCES test_stress.cpp
    LIBS steadyhand_static steadyhand_yost_emulator
    LABELS robustness
    TIMEOUT 180)
  target_include_directories(stress_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/drivers/yost)
endif()
