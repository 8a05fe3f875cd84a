# The experiments library and its commands (issue 5, second half): the cube-task state machine
# and Table 1, `steadyhand cube-stats` and `steadyhand static-test`.
if(NOT TARGET steadyhand_experiments)
  return()
endif()
pkg_check_modules(STB_TESTS REQUIRED IMPORTED_TARGET stb)
steadyhand_gtest(experiments_tests
  SOURCES test_cube_task.cpp test_cube_participant.cpp test_experiment_cli.cpp
          test_cube_task_api.cpp test_static_plot_layout.cpp test_table1_text.cpp
  LIBS steadyhand_experiments steadyhand::steadyhand PkgConfig::STB_TESTS
  TIMEOUT 120)
target_include_directories(experiments_tests SYSTEM PRIVATE ${STB_TESTS_INCLUDE_DIRS})
# The plot's raster (white-box: a test draws text with it to check the layout's text boxes).
target_include_directories(experiments_tests PRIVATE ${PROJECT_SOURCE_DIR}/native/experiments/src)
