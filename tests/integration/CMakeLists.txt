# Whole-system behaviour on the simulated glove: the paper's static test, moving scenarios
# with bounds (and deliberately broken filters that must fail them), the CLI.
steadyhand_gtest(integration_tests
  SOURCES
    test_static_paper.cpp
    test_moving_scenarios.cpp
    test_tracker_sim.cpp
  LIBS steadyhand_static steadyhand_test_faulty_filter
  TIMEOUT 600)
add_test(NAME cli_stream_sim
  COMMAND $<TARGET_FILE:steadyhand_cli> stream --duration 1.5 --rate 5 sim:?motion=flex)
set_tests_properties(cli_stream_sim PROPERTIES
  PASS_REGULAR_EXPRESSION "right index_intermediate [-0-9.]+ [-0-9.]+ [-0-9.]+ .* OPT[-t]"
  TIMEOUT 60)
add_test(NAME cli_stream_bad_uri COMMAND $<TARGET_FILE:steadyhand_cli> stream sim:?colour=red)
set_tests_properties(cli_stream_bad_uri PROPERTIES WILL_FAIL ON TIMEOUT 30)
