steadyhand_gtest(unit_tests
  SOURCES
    test_uri.cpp
    test_filter_equations.cpp
    test_gap_bridge.cpp
    test_conventions.cpp
    test_skeleton.cpp
    test_seqlock.cpp
    test_glove_model.cpp
    test_optical_match.cpp
  LIBS steadyhand_static)
