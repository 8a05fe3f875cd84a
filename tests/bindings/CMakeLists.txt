# Engine-binding tests: each engine's folder decides what it can run here.
add_subdirectory(csharp)
add_subdirectory(godot)

# One default everywhere: no binding, demo or CLI code chooses a filter mode by itself (the
# library's default is used unless the user asks); the self-test plants violations in a copy.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME default_mode_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_default_mode.py
                   --root ${PROJECT_SOURCE_DIR})
  add_test(NAME default_mode_check_selftest
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_default_mode.py
                   --self-test --root ${PROJECT_SOURCE_DIR})
  set_tests_properties(default_mode_check default_mode_check_selftest PROPERTIES
                       TIMEOUT 120 LABELS bindings)
else()
  message(STATUS "steadyhand: default-mode check skipped: python3 not found")
endif()
