# Fuzz targets for every parser of outside bytes. In every build, each target's entry point
# replays its committed seed corpus and crash regressions (a normal CTest test). With
# STEADYHAND_FUZZ=ON (clang; preset `fuzz`), each is also a libFuzzer executable that CTest
# runs for STEADYHAND_FUZZ_SECONDS under ASan+UBSan, failing on any crash, leak, timeout or
# too few executions. Longer runs: tools/fuzz.sh.
set(STEADYHAND_FUZZ_SECONDS 45 CACHE STRING "Seconds each fuzz target runs in CTest")

# name  library  minimum executions in the CTest run
set(fuzz_targets
  "yost_decoder|steadyhand_yost_codec|50000"
  "uri|steadyhand_core|20000"
  "recording_reader|steadyhand_core|5000"
  "osc_decoder|steadyhand_output|50000")
if(STEADYHAND_WITH_NATNET)
  list(APPEND fuzz_targets "natnet_parser|steadyhand_natnet_proto|100000")
endif()

foreach(entry ${fuzz_targets})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 lib)
  list(GET parts 2 min_execs)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  if(STEADYHAND_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${lib})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz_${name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}>
              ${corpus} ${STEADYHAND_FUZZ_SECONDS} ${min_execs} ${CMAKE_CURRENT_BINARY_DIR}/work_${name})
    set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 600 LABELS fuzz)
  else()
    add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_inputs_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE ${lib})
    set(inputs ${corpus})
    if(EXISTS ${regressions})
      list(APPEND inputs ${regressions})
    endif()
    add_test(NAME fuzz_corpus_${name} COMMAND fuzz_replay_${name} ${inputs})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
endforeach()
