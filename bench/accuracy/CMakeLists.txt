# Accuracy and cost benchmark (issue 9): steadyhand's modes on the BROAD trials and the
# simulator, and per-sample / per-read costs with Google Benchmark. Driven by tools/bench.sh,
# which also measures the anchors (VQF, x-io Fusion) in the same run. Asserts nothing.
include(${CMAKE_CURRENT_SOURCE_DIR}/broad_lib.cmake)

add_executable(steadyhand_bench_accuracy bench_accuracy.cpp)
target_link_libraries(steadyhand_bench_accuracy PRIVATE steadyhand_broad nlohmann_json::nlohmann_json)
target_compile_definitions(steadyhand_bench_accuracy PRIVATE
                           STEADYHAND_BROAD_DIR_DEFAULT="${STEADYHAND_BROAD_DIR}")
steadyhand_warnings(steadyhand_bench_accuracy)

find_package(benchmark REQUIRED)
add_executable(steadyhand_bench_cost bench_cost.cpp)
target_link_libraries(steadyhand_bench_cost PRIVATE steadyhand_broad benchmark::benchmark)
target_compile_definitions(steadyhand_bench_cost PRIVATE
                           STEADYHAND_BROAD_DIR_DEFAULT="${STEADYHAND_BROAD_DIR}")
steadyhand_warnings(steadyhand_bench_cost)

add_executable(steadyhand_bench_stress bench_stress.cpp)
target_link_libraries(steadyhand_bench_stress PRIVATE steadyhand_broad nlohmann_json::nlohmann_json)
steadyhand_warnings(steadyhand_bench_stress)
