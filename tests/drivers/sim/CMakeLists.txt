# The simulated glove's model (the sim: driver's motions and sensor readings) and the sim:
# source through the C API (its options, channels and tracked segments, in simulated time).
steadyhand_gtest(sim_tests
  SOURCES test_glove_model.cpp test_sim_source.cpp
  LIBS steadyhand_static)
