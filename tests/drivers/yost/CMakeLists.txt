# Yost 3-Space driver tests (issue 3).
steadyhand_gtest(yost_codec_tests
  SOURCES test_yost_codec.cpp
  LIBS steadyhand_yost_codec
  LABELS yost
  TIMEOUT 60)

if(STEADYHAND_WITH_YOST)
  # pty_shim.c: the test-only ioctl interposer that lets libserialport open a pty
  # (PLATFORM.md §2). It lives in these executables only, never in the library.
  steadyhand_gtest(yost_e2e_tests
    SOURCES test_yost_e2e.cpp pty_shim.c
    LIBS steadyhand_static steadyhand_yost_emulator ${CMAKE_DL_LIBS}
    LABELS yost
    TIMEOUT 90)
  steadyhand_gtest(yost_fault_tests
    SOURCES test_yost_faults.cpp pty_shim.c
    LIBS steadyhand_static steadyhand_yost_emulator ${CMAKE_DL_LIBS}
    LABELS yost robustness
    TIMEOUT 90)
  # libserialport is dlopen()ed: the shim's ioctl must be in the executables' dynamic symbol
  # table to interpose for it (nothing at link time references it any more).
  foreach(t yost_e2e_tests yost_fault_tests)
    target_link_options(${t} PRIVATE "LINKER:--export-dynamic-symbol=ioctl")
  endforeach()
  add_test(NAME yost_cli_probe_emulated
    COMMAND sh -c "d=$(mktemp -d) && ( \"$0\" emulate yost --sensors 1 --link-dir \"$d\" --duration 3 >/dev/null & ) && sleep 0.5 && \"$0\" probe \"$d/imu0\"; r=$?; sleep 3; rmdir \"$d\" 2>/dev/null; exit $r"
            $<TARGET_FILE:steadyhand_cli>)
  set_tests_properties(yost_cli_probe_emulated PROPERTIES
    PASS_REGULAR_EXPRESSION "serial +12345678.*firmware +01Jan2016E00" LABELS yost TIMEOUT 30)
  add_test(NAME yost_cli_list COMMAND $<TARGET_FILE:steadyhand_cli> list)
  set_tests_properties(yost_cli_list PROPERTIES
    PASS_REGULAR_EXPRESSION "port\\(s\\), [0-9]+ Yost sensor\\(s\\)" LABELS yost TIMEOUT 30)
endif()
