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
