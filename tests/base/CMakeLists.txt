# The base layer: URIs, the seqlock and the latency histogram.
steadyhand_gtest(base_tests
  SOURCES test_uri.cpp test_seqlock.cpp test_latency_histogram.cpp
  LIBS steadyhand_static)
