# The public C API, through the shared library exactly as users link it.
steadyhand_gtest(api_tests
  SOURCES
    test_lifecycle.cpp
    test_misuse_pointers.cpp
    test_misuse_handles.cpp
    test_misuse_versions.cpp
    test_misuse_values.cpp
    test_misuse_state.cpp
    test_misuse_logging.cpp
    test_threads.cpp
    test_calibration.cpp
    test_standalone_filter.cpp
    test_filter_batch.cpp
    test_compare_modes.cpp
    test_serial_ports.cpp
  LIBS steadyhand::steadyhand
  LABELS robustness)

# The header compiles as strict C99 and the boundary structs have the documented layout.
add_executable(abi_check_c99 abi_check.c)
target_link_libraries(abi_check_c99 PRIVATE steadyhand::steadyhand)
set_target_properties(abi_check_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(abi_check_c99 PRIVATE -std=c99 -pedantic-errors -Wall -Wextra -Werror)
add_test(NAME abi_check_c99 COMMAND abi_check_c99)
