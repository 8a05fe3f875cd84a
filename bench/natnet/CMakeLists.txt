# NatNet benchmarks (issue 4): parse cost per frame and emulator-send -> sample latency.
# Plain C++ printing figures; run: build/<preset>/bench/natnet/natnet_bench
add_executable(natnet_bench natnet_bench.cpp)
target_link_libraries(natnet_bench PRIVATE steadyhand_static steadyhand_natnet_emulator)
steadyhand_warnings(natnet_bench)
