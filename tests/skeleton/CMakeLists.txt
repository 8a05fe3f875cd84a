# The skeleton layer: the hand model, the distal coupling, flexion.
steadyhand_gtest(skeleton_tests
  SOURCES test_skeleton.cpp
  LIBS steadyhand_static)
