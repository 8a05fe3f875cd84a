# The GLFW demo (issue 6). Links only the public C API (the shared libsteadyhand) and the
# experiments library; GLFW 3.3, OpenGL 3.3 core (no loader on Linux), EGL for headless runs
# without an X server, Dear ImGui 1.86 from Debian (its libimgui.a has the GLFW and OpenGL3
# backends), stb_image_write for screenshots.
include(${CMAKE_CURRENT_SOURCE_DIR}/demo_deps.cmake)
if(NOT STEADYHAND_DEMO_DEPS_FOUND)
  return()
endif()

add_executable(steadyhand_demo
  src/main.cpp
  src/options.cpp
  src/demo_app.cpp
  src/tracking.cpp
  src/experiments.cpp
  src/camera_control.cpp
  src/layout_report.cpp
  src/plots.cpp
  src/context.cpp
  src/renderer.cpp
  src/panels/panel_layout.cpp
  src/panels/pane_view.cpp
  src/panels/source_panel.cpp
  src/panels/status_panel.cpp
  src/panels/plots_panel.cpp
  src/panels/experiments_panel.cpp
  src/hand_shapes.cpp
  src/table1_view.cpp
)
target_include_directories(steadyhand_demo SYSTEM PRIVATE ${IMGUI_INCLUDE_DIRS})
target_link_libraries(steadyhand_demo PRIVATE
  steadyhand_experiments steadyhand::steadyhand
  PkgConfig::IMGUI glfw OpenGL::OpenGL OpenGL::EGL ${CMAKE_DL_LIBS})
steadyhand_warnings(steadyhand_demo)
install(TARGETS steadyhand_demo RUNTIME DESTINATION bin)
