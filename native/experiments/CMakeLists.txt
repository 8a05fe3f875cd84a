# The paper's experiments (static test, cube task, Table 1) on the public C API only.
#
# A static library compiled against steadyhand.h alone: it links no steadyhand target, so
# each consumer brings the implementation of the C API it already links: the CLI and the
# white-box tests `steadyhand_static`, the demo and the API tests the shared `steadyhand`.
# (One compiled copy serves both; nothing in it can reach the library's internals.)
add_library(steadyhand_experiments STATIC
  src/cube_task.cpp
  src/static_test.cpp
  src/raster.cpp
)
target_include_directories(steadyhand_experiments
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
         $<TARGET_PROPERTY:steadyhand,INTERFACE_INCLUDE_DIRECTORIES>)
# stb_image_write (libstb-dev's header, compiled into raster.cpp: nothing links libstb.so) writes
# the PNG plots; stb_easy_font draws their text.
pkg_check_modules(STB REQUIRED stb)
target_include_directories(steadyhand_experiments SYSTEM PRIVATE ${STB_INCLUDE_DIRS})
steadyhand_warnings(steadyhand_experiments)
