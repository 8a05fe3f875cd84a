# The Python package (python/): its pytest suite, one CTest test per file, against the library
# this build made (STEADYHAND_LIBRARY), in a venv with numpy and pytest from PyPI that the
# fixture test makes once per build tree. Under ASan the sanitizer runtime (and libstdc++) is
# preloaded into Python with leak detection off (the interpreter's own allocations are not
# ours to check);
# not under TSan: an uninstrumented interpreter's threads make its reports meaningless.
if(STEADYHAND_SANITIZE MATCHES "thread")
  message(STATUS "steadyhand: the Python package's tests are not run under TSan")
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_FOUND)
  message(STATUS "steadyhand: the Python package's tests are skipped (no python3)")
  return()
endif()

add_executable(filter_reference filter_reference.cpp)
target_link_libraries(filter_reference PRIVATE steadyhand::steadyhand)
steadyhand_warnings(filter_reference)

set(SH_PY_VENV ${CMAKE_CURRENT_BINARY_DIR}/venv)
add_test(NAME python_venv
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_venv.sh ${Python3_EXECUTABLE} ${SH_PY_VENV})
set_tests_properties(python_venv PROPERTIES FIXTURES_SETUP python_venv TIMEOUT 600 LABELS python)

set(env "STEADYHAND_LIBRARY=$<TARGET_FILE:steadyhand>"
        "STEADYHAND_FILTER_REFERENCE=$<TARGET_FILE:filter_reference>"
        "STEADYHAND_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data"
        "STEADYHAND_ABI_LAYOUT=${PROJECT_SOURCE_DIR}/tests/api/abi_layout.h"
        "PYTHONPATH=${PROJECT_SOURCE_DIR}/python/src"
        "PYTHONDONTWRITEBYTECODE=1")
if(STEADYHAND_SANITIZE MATCHES "address")
  # The ASan runtime must come first; libstdc++ with it, or ASan's __cxa_throw interceptor
  # finds no real one (the interpreter does not link libstdc++: the library brings it later).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                  OUTPUT_VARIABLE cxx_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND env "LD_PRELOAD=${asan_rt}:${cxx_rt}" "ASAN_OPTIONS=detect_leaks=0")
endif()
file(GLOB py_tests RELATIVE ${PROJECT_SOURCE_DIR}/python/tests
     ${PROJECT_SOURCE_DIR}/python/tests/test_*.py)
foreach(t ${py_tests})
  string(REPLACE ".py" "" name ${t})
  add_test(NAME python.${name}
    COMMAND ${SH_PY_VENV}/bin/python -m pytest -q -p no:cacheprovider
            ${PROJECT_SOURCE_DIR}/python/tests/${t})
  set_tests_properties(python.${name} PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 300
                       LABELS python ENVIRONMENT "${env}")
endforeach()

# The example: a BROAD trial beside VQF, plotted; it says it skipped when ../shared/data/broad is
# absent (a user's clone, CI).
add_test(NAME python.example_broad_vs_vqf
  COMMAND ${SH_PY_VENV}/bin/python ${PROJECT_SOURCE_DIR}/python/examples/broad_vs_vqf.py
          ${PROJECT_SOURCE_DIR}/../shared/data/broad -o ${CMAKE_CURRENT_BINARY_DIR}/broad_error.png)
set_tests_properties(python.example_broad_vs_vqf PROPERTIES FIXTURES_REQUIRED python_venv
                     TIMEOUT 300 LABELS python ENVIRONMENT "${env}"
                     PASS_REGULAR_EXPRESSION "wrote .*broad_error.png|skipped: no BROAD data")

# The package as a user gets it: `pip wheel ./python` (scikit-build-core from PyPI builds the
# library from this CMake project), then the wheel installed into a fresh venv and used from
# an empty folder, with nothing of this build tree in reach. Once, in the plain build: it
# compiles the library again (Release) and takes a few minutes.
if(NOT STEADYHAND_SANITIZE)
  add_test(NAME python.wheel
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_wheel.sh ${Python3_EXECUTABLE}
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/wheel)
  set_tests_properties(python.wheel PROPERTIES TIMEOUT 1500 LABELS python)
endif()
