# The filter layer: the paper's equations, the sample-gap bridge, the conventions.
steadyhand_gtest(filter_tests
  SOURCES test_filter_equations.cpp test_gap_bridge.cpp test_conventions.cpp
  LIBS steadyhand_static)

# The orientation filter's stress suite (simulated time): the public filter with its defaults
# against the bounds of common/stress_harness.hpp, at four rates and two seeds. Numeric and
# single-threaded: run in the plain build only (the sanitizer builds would double its time).
if(NOT STEADYHAND_SANITIZE)
  steadyhand_gtest(filter_stress_tests
    SOURCES test_filter_stress.cpp
    LIBS steadyhand_static steadyhand_test_faulty_filter
    LABELS filter
    TIMEOUT 300)
  # The same scenarios through a tracker with three IMUs (sim: sources in simulated time).
  steadyhand_gtest(filter_stress_tracker_tests
    SOURCES test_filter_stress_tracker.cpp
    LIBS steadyhand_static
    LABELS filter
    TIMEOUT 300)
endif()

# Issue 9: a fast accuracy regression on one shared BROAD trial and on the simulator, both
# modes, and the check that README.md's benchmark table equals bench/RESULTS.md's.
include(${PROJECT_SOURCE_DIR}/bench/accuracy/broad_lib.cmake)
steadyhand_gtest(accuracy_regression_tests
  SOURCES test_accuracy_regression.cpp
  LIBS steadyhand_broad steadyhand_test_faulty_filter
  LABELS accuracy
  TIMEOUT 120)
target_compile_definitions(accuracy_regression_tests PRIVATE
  STEADYHAND_BROAD_DIR_DEFAULT="${STEADYHAND_BROAD_DIR}"
  STEADYHAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
