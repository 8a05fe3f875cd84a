// Where the demo draws: a GLFW window (visible, or hidden for --headless under X), or an EGL
// surfaceless context when there is no X server. Headless frames go to an offscreen FBO.
#pragma once

#include <string>
#include <vector>

struct GLFWwindow;

namespace demo {

enum class Backend { GlfwWindow, GlfwHidden, EglSurfaceless };

class Context {
 public:
  ~Context();
  /// headless: hidden GLFW window when DISPLAY is set (and works), else EGL surfaceless.
  bool create(bool headless, int width, int height, std::string* error);
  Backend backend() const { return backend_; }
  GLFWwindow* window() const { return window_; }
  const char* backend_name() const;
  /// Binds the target of this frame (the FBO when headless) and returns its size.
  void begin_frame(int* width, int* height);
  /// Window: swaps buffers and polls events. Headless: nothing.
  void end_frame();
  bool should_close() const;
  /// Reads the current frame (RGB, top row first).
  std::vector<unsigned char> read_pixels(int* width, int* height) const;

 private:
  bool create_fbo(std::string* error);
  Backend backend_ = Backend::GlfwWindow;
  GLFWwindow* window_ = nullptr;
  void* egl_display_ = nullptr;
  void* egl_context_ = nullptr;
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
  bool glfw_inited_ = false;
};

}  // namespace demo
