# Faults across drivers while a recording runs (the hardening issue): the Yost emulator on
# pseudo-terminals and the NatNet emulator on 127.0.0.1 feed one recording tracker.
if(STEADYHAND_WITH_YOST AND STEADYHAND_WITH_NATNET)
  steadyhand_gtest(faults_while_recording_test
    SOURCES test_faults_while_recording.cpp
    LIBS steadyhand_static steadyhand_yost_emulator steadyhand_natnet_glove_scene
    LABELS robustness
    TIMEOUT 120)
  target_include_directories(faults_while_recording_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/drivers/yost)
endif()

# The robustness report (docs/robustness.md, tools/robustness.sh): its generator counts
# honestly, and the committed report is generated, clean and covers every ledger test.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME robustness_report_generator
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py generator ${PROJECT_SOURCE_DIR})
  add_test(NAME robustness_report_current
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py current ${PROJECT_SOURCE_DIR})
  set_tests_properties(robustness_report_generator robustness_report_current PROPERTIES
    LABELS docs TIMEOUT 60)
endif()
