# Issue 9: a fast accuracy regression on one shared BROAD trial and on the simulator, both
# modes, and the check that README.md's benchmark table equals bench/RESULTS.md's.
include(${PROJECT_SOURCE_DIR}/bench/accuracy/broad_lib.cmake)
steadyhand_gtest(test_accuracy_regression
  SOURCES test_accuracy_regression.cpp
  LIBS steadyhand_broad steadyhand_test_faulty_filter
  LABELS accuracy
  TIMEOUT 120)
target_compile_definitions(test_accuracy_regression PRIVATE
  STEADYHAND_BROAD_DIR_DEFAULT="${STEADYHAND_BROAD_DIR}"
  STEADYHAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
