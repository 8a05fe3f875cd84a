# The base layer: URIs and the seqlock.
steadyhand_gtest(base_tests
  SOURCES test_uri.cpp test_seqlock.cpp
  LIBS steadyhand_static)
