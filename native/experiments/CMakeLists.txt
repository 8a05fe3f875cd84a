# The paper's experiments (static test, cube task, Table 1) on the public C API only.
#
# A static library compiled against steadyhand.h alone: it links no steadyhand target, so
# each consumer brings the implementation of the C API it already links: the CLI and the
# white-box tests `steadyhand_static`, the demo and the API tests the shared `steadyhand`.
# (One compiled copy serves both; nothing in it can reach the library's internals.)
add_library(steadyhand_experiments STATIC
  src/cube_task.cpp
  src/static_test.cpp
  src/static_plot_layout.cpp
  src/raster.cpp
)
target_include_directories(steadyhand_experiments
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
         $<TARGET_PROPERTY:steadyhand,INTERFACE_INCLUDE_DIRECTORIES>)
# stb_image_write (libstb-dev's header, compiled in: nothing links libstb.so) writes the PNG
# plots; stb_easy_font draws their text.
if(CMAKE_CROSSCOMPILING AND WIN32)
  # The same headers through the cross build's private include folder (SteadyhandCrossDeps).
  target_include_directories(steadyhand_experiments SYSTEM PRIVATE ${STEADYHAND_CROSS_INCLUDE_DIR}/stb)
else()
  pkg_check_modules(STB REQUIRED stb)
  target_include_directories(steadyhand_experiments SYSTEM PRIVATE ${STB_INCLUDE_DIRS})
endif()
if(WIN32)
  # Only the CLI uses it on Windows, with steadyhand_static: no dllimport.
  target_compile_definitions(steadyhand_experiments PRIVATE SH_STATIC=1)
endif()
steadyhand_warnings(steadyhand_experiments)
