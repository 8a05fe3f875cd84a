# Pose-output benchmark (issue 19): encode cost beside liblo and a memcpy, achieved rate and
# latency of vmc:// and osc:// through the C API. Plain C++ printing figures; run:
# build/<preset>/bench/output/steadyhand_bench_output [SECONDS] [--quick] [--markdown FILE]
add_executable(steadyhand_bench_output bench_output.cpp)
target_link_libraries(steadyhand_bench_output PRIVATE steadyhand_static)
steadyhand_warnings(steadyhand_bench_output)
# liblo (Debian liblo-dev) encodes the same messages as an anchor; without it, its column is
# skipped and the program says so.
pkg_check_modules(LIBLO IMPORTED_TARGET liblo)
if(LIBLO_FOUND)
  target_link_libraries(steadyhand_bench_output PRIVATE PkgConfig::LIBLO)
  target_compile_definitions(steadyhand_bench_output PRIVATE
                             STEADYHAND_BENCH_LIBLO="${LIBLO_VERSION}")
else()
  message(STATUS "steadyhand: liblo not found (Debian: liblo-dev): bench_output without its "
                 "liblo column")
endif()
