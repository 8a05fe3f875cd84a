# Test suite. Every test is a CTest test; gtest executables are discovered per test case.
include(GoogleTest)

# steadyhand_gtest(NAME SOURCES... [LIBS libs...] [LABELS labels...])
function(steadyhand_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  steadyhand_warnings(${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set(props TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "STEADYHAND_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data"
    ENVIRONMENT_MODIFICATION "STEADYHAND_CLI=set:$<TARGET_FILE:steadyhand_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
  if(T_LABELS)
    # Not through PROPERTIES: gtest_discover_tests flattens a list value there (LABELS a;b
    # became "LABELS a b": label a and a stray argument, so a second label was lost). A second
    # test include file, run after the discovered tests are defined, sets the whole list.
    set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(WRITE "${labels_file}"
      "foreach(t IN LISTS ${name}_TESTS)\n"
      "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${T_LABELS}\")\n"
      "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
  endif()
endfunction()

if(STEADYHAND_FUZZ)
  # The fuzz build (clang + libFuzzer) runs only the fuzz targets.
  add_subdirectory(fuzz)
  return()
endif()

# The filter with fault injection (the broken variants): a test-only build of its sources.
add_library(steadyhand_test_faulty_filter STATIC common/faulty_filter.cpp)
target_link_libraries(steadyhand_test_faulty_filter PUBLIC steadyhand_core)
target_include_directories(steadyhand_test_faulty_filter PUBLIC ${PROJECT_SOURCE_DIR}/tests)
steadyhand_warnings(steadyhand_test_faulty_filter)
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_source_files_properties(common/faulty_filter.cpp PROPERTIES COMPILE_OPTIONS "-O2")
endif()

# One folder per module, as in native/src (and the bindings, the demo, the experiments), and the
# checks that span them (abi, layers, package, robustness). Test files are test_<what>.cpp.
foreach(part base filter skeleton record drivers/sim drivers/yost core output api abi layers
             package bindings python fuzz demo experiments robustness)
  add_subdirectory(${part})
endforeach()
if(STEADYHAND_WITH_NATNET)
  add_subdirectory(drivers/natnet)
endif()
