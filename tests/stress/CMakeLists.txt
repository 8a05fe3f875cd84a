# Stress: pose readers at high rate on several threads while sources are added, started,
# stopped, unplugged (the Yost emulator) and removed; then the tracker is destroyed.
if(STEADYHAND_WITH_YOST)
  steadyhand_gtest(stress_tests
    SOURCES test_stress.cpp
    LIBS steadyhand_static steadyhand_yost_emulator
    LABELS robustness
    TIMEOUT 180)
  target_include_directories(stress_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/drivers/yost)
endif()
