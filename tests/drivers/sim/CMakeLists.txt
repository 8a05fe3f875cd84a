# The simulated glove's model (the sim: driver's motions and sensor readings).
steadyhand_gtest(sim_tests
  SOURCES test_glove_model.cpp
  LIBS steadyhand_static)
