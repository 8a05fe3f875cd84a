# The pose outputs (native/src/output): the OSC codec against the golden VMC datagrams and by
# property, the VMC mapping, the outputs through the C API on a real UDP socket, and a receiver
# nobody here wrote (python-osc, PyPI) on 127.0.0.1.
steadyhand_gtest(output_tests
  SOURCES test_osc.cpp test_vmc_mapping.cpp test_pose_output.cpp
  LIBS steadyhand_static
  LABELS output robustness)

add_executable(vmc_golden_sender vmc_golden_sender.cpp)
target_link_libraries(vmc_golden_sender PRIVATE steadyhand_static)
target_include_directories(vmc_golden_sender PRIVATE ${PROJECT_SOURCE_DIR}/tests)
steadyhand_warnings(vmc_golden_sender)

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_FOUND OR NOT STEADYHAND_BUILD_TOOLS)
  message(STATUS "steadyhand: the python-osc receiver tests are skipped (no python3 or no tool)")
  return()
endif()
# A venv with python-osc 1.10.2 (PyPI), made once per build tree by the fixture test.
set(SH_PYOSC_VENV ${CMAKE_CURRENT_BINARY_DIR}/python-osc-venv)
add_test(NAME vmc_python_osc_venv
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_pyosc_venv.sh ${Python3_EXECUTABLE} ${SH_PYOSC_VENV})
set_tests_properties(vmc_python_osc_venv PROPERTIES FIXTURES_SETUP python_osc TIMEOUT 300
                     LABELS output)
foreach(case tpose curl sim replay)
  add_test(NAME vmc_python_osc.${case}
    COMMAND ${SH_PYOSC_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/receive_with_python_osc.py
            ${case} $<TARGET_FILE:vmc_golden_sender> $<TARGET_FILE:steadyhand_cli>)
  set_tests_properties(vmc_python_osc.${case} PROPERTIES FIXTURES_REQUIRED python_osc TIMEOUT 60
                       LABELS output)
endforeach()
