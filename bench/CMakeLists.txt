# Benchmarks: built with -DSTEADYHAND_BUILD_BENCH=ON (release builds), run by hand or by
# bench/run.sh; they print their figures and never assert timings.
add_executable(bench_core core/bench_core.cpp)
target_link_libraries(bench_core PRIVATE steadyhand_static)
target_include_directories(bench_core PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_executable(steadyhand_bench_scale scale/bench_scale.cpp)
target_link_libraries(steadyhand_bench_scale PRIVATE steadyhand_static)
target_include_directories(steadyhand_bench_scale PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
steadyhand_warnings(steadyhand_bench_scale)
add_subdirectory(yost)
if(STEADYHAND_WITH_NATNET)
  add_subdirectory(natnet)
endif()
add_subdirectory(accuracy)
