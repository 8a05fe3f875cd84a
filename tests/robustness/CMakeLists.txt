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
