# The GLFW demo in headless mode (issue 6): pixels at the projected palm, green while flexed,
# the simulated participant's cube task, the live static test; the hand's look (measured vs
# inferred colours, the drawing inside hand_bounds) and the camera's framing (the demo's
# hand_shapes.cpp compiled in). The demo renders with EGL
# surfaceless (no X server needed); one test also runs it in a hidden GLFW window under
# xvfb-run when that is installed. Only built with -DSTEADYHAND_BUILD_DEMO=ON.
if(NOT STEADYHAND_BUILD_DEMO)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/demo/demo_deps.cmake)
if(NOT STEADYHAND_DEMO_DEPS_FOUND)
  return()
endif()
pkg_check_modules(STB_DEMO_TESTS REQUIRED IMPORTED_TARGET stb)
steadyhand_gtest(demo_tests
  SOURCES test_demo_headless.cpp test_demo_hand_look.cpp
          ${PROJECT_SOURCE_DIR}/demo/src/hand_shapes.cpp
  LIBS steadyhand::steadyhand PkgConfig::STB_DEMO_TESTS
  LABELS gl
  TIMEOUT 180)
target_include_directories(demo_tests SYSTEM PRIVATE ${STB_DEMO_TESTS_INCLUDE_DIRS})
target_include_directories(demo_tests PRIVATE ${PROJECT_SOURCE_DIR}/demo/src)
target_compile_definitions(demo_tests PRIVATE SH_DEMO_EXE="$<TARGET_FILE:steadyhand_demo>"
                                              SH_DEMO_TSAN_SUPP="${CMAKE_CURRENT_SOURCE_DIR}/mesa.tsan.supp")
add_dependencies(demo_tests steadyhand_demo)

# The demo checked as a person would look (issue 18): labels uncovered, the hand on the truth
# with correction and off it without, an unplugged Yost emulator's segments grey, a window
# driven by xdotool under Xvfb with a Yost emulator on a pty. Not in sanitizer builds: Mesa's
# GL leaks under ASan and is uninstrumented for TSan; the dev preset runs them.
if(NOT STEADYHAND_SANITIZE AND TARGET steadyhand_cli)
  steadyhand_gtest(demo_look_tests
    SOURCES test_demo_look.cpp
    LIBS steadyhand::steadyhand PkgConfig::STB_DEMO_TESTS nlohmann_json::nlohmann_json
    LABELS gl
    TIMEOUT 120)
  target_include_directories(demo_look_tests SYSTEM PRIVATE ${STB_DEMO_TESTS_INCLUDE_DIRS})
  target_compile_definitions(demo_look_tests PRIVATE SH_DEMO_EXE="$<TARGET_FILE:steadyhand_demo>"
                                                     SH_CLI_EXE="$<TARGET_FILE:steadyhand_cli>"
                                                     SH_DEMO_TSAN_SUPP="${CMAKE_CURRENT_SOURCE_DIR}/mesa.tsan.supp")
  add_dependencies(demo_look_tests steadyhand_demo steadyhand_cli)
endif()
