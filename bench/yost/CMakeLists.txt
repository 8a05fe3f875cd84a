# Yost 3-Space driver benchmark (issues 3, 16): `bench_yost [SECONDS] [--scale] [--markdown F]`
# prints decode cost, end-to-end latency p50/p99/max and its stages, driver-thread CPU, and
# with --scale how many pty sensors at 1 kHz the machine sustains. Nothing is asserted.
if(STEADYHAND_WITH_YOST)
  add_executable(bench_yost bench_yost.cpp)
  target_link_libraries(bench_yost PRIVATE steadyhand_static steadyhand_yost_emulator steadyhand_yost_codec)
  target_include_directories(bench_yost PRIVATE ${PROJECT_SOURCE_DIR}/bench)
  steadyhand_warnings(bench_yost)
endif()
