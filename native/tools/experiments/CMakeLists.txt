# `steadyhand static-test` and `steadyhand cube-stats` (issue 5): thin front ends over the
# experiments library (native/experiments), which the demo and the tests share.
target_sources(steadyhand_cli PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/cmd_static_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cmd_cube_stats.cpp)
# The experiments library calls the C API: the static library again after it (link order).
target_link_libraries(steadyhand_cli PRIVATE steadyhand_experiments steadyhand_static)
target_compile_definitions(steadyhand_cli PRIVATE SH_CLI_WITH_EXPERIMENTS=1)
