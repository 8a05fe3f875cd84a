# Finds what the demo needs; sets STEADYHAND_DEMO_DEPS_FOUND. Included by demo/ and
# tests/demo/ (which comes first in the build), so both agree on whether the demo exists.
find_package(glfw3 3.3 QUIET)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL QUIET COMPONENTS OpenGL EGL)
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET GLOBAL imgui)
pkg_check_modules(STB QUIET IMPORTED_TARGET GLOBAL stb)
if(glfw3_FOUND AND OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND AND IMGUI_FOUND AND STB_FOUND)
  set(STEADYHAND_DEMO_DEPS_FOUND TRUE)
else()
  set(STEADYHAND_DEMO_DEPS_FOUND FALSE)
  message(WARNING "steadyhand: the demo is not built: it needs GLFW 3.3, OpenGL + EGL (glvnd), "
                  "Dear ImGui and stb (Debian: libglfw3-dev libgl-dev libegl-dev libopengl-dev "
                  "libimgui-dev libstb-dev)")
endif()
