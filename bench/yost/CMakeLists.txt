# Yost 3-Space driver benchmark (issue 3): `bench_yost [SECONDS]` prints decode cost,
# end-to-end latency p50/p99 and driver-thread CPU. Not a test; nothing is asserted.
if(STEADYHAND_WITH_YOST)
  add_executable(bench_yost bench_yost.cpp)
  target_link_libraries(bench_yost PRIVATE steadyhand_static steadyhand_yost_emulator steadyhand_yost_codec)
  steadyhand_warnings(bench_yost)
endif()
