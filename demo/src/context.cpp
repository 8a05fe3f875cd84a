#include "context.hpp"

#include <cstdio>
#include <cstdlib>

#include "gl.hpp"
#define GLFW_INCLUDE_NONE
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLFW/glfw3.h>

namespace demo {

namespace {
void glfw_error(int code, const char* msg) {
  std::fprintf(stderr, "demo: GLFW error %d: %s\n", code, msg);
}
}  // namespace

Context::~Context() {
  if (fbo_) {
    glDeleteFramebuffers(1, &fbo_);
    glDeleteRenderbuffers(1, &color_);
    glDeleteRenderbuffers(1, &depth_);
  }
  if (window_) glfwDestroyWindow(window_);
  if (glfw_inited_) glfwTerminate();
  if (egl_display_) {
    EGLDisplay d = static_cast<EGLDisplay>(egl_display_);
    eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (egl_context_) eglDestroyContext(d, static_cast<EGLContext>(egl_context_));
    eglTerminate(d);
  }
}

const char* Context::backend_name() const {
  switch (backend_) {
    case Backend::GlfwWindow: return "GLFW window";
    case Backend::GlfwHidden: return "hidden GLFW window (X server)";
    default: return "EGL surfaceless (no X server)";
  }
}

bool Context::create(bool headless, int width, int height, std::string* error) {
  width_ = width;
  height_ = height;
  const char* display = std::getenv("DISPLAY");
  bool try_glfw = !headless || (display && *display);
  if (try_glfw) {
    glfwSetErrorCallback(glfw_error);
    if (glfwInit()) {
      glfw_inited_ = true;
      glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
      glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
      glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
      glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
      glfwWindowHint(GLFW_VISIBLE, headless ? GLFW_FALSE : GLFW_TRUE);
      window_ = glfwCreateWindow(width, height, "steadyhand demo", nullptr, nullptr);
      if (window_) {
        glfwMakeContextCurrent(window_);
        glfwSwapInterval(headless ? 0 : 1);
        backend_ = headless ? Backend::GlfwHidden : Backend::GlfwWindow;
        return headless ? create_fbo(error) : true;
      }
      glfwTerminate();
      glfw_inited_ = false;
    }
    if (!headless) {
      *error = "cannot open a window (no display?); use --headless";
      return false;
    }
  }
  // EGL on Mesa's surfaceless platform: no X server needed.
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) {
    *error = "EGL has no eglGetPlatformDisplayEXT";
    return false;
  }
  EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (d == EGL_NO_DISPLAY || !eglInitialize(d, &major, &minor)) {
    *error = "cannot initialise EGL (surfaceless platform)";
    return false;
  }
  egl_display_ = d;
  if (!eglBindAPI(EGL_OPENGL_API)) {
    *error = "EGL: no desktop OpenGL";
    return false;
  }
  const EGLint cfg_attr[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                             EGL_NONE};
  EGLConfig cfg;
  EGLint n = 0;
  if (!eglChooseConfig(d, cfg_attr, &cfg, 1, &n) || n < 1) {
    const EGLint any[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    if (!eglChooseConfig(d, any, &cfg, 1, &n) || n < 1) {
      *error = "EGL: no OpenGL config";
      return false;
    }
  }
  const EGLint ctx_attr[] = {EGL_CONTEXT_MAJOR_VERSION,
                             3,
                             EGL_CONTEXT_MINOR_VERSION,
                             3,
                             EGL_CONTEXT_OPENGL_PROFILE_MASK,
                             EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                             EGL_NONE};
  EGLContext c = eglCreateContext(d, cfg, EGL_NO_CONTEXT, ctx_attr);
  if (c == EGL_NO_CONTEXT || !eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
    *error = "EGL: cannot create an OpenGL 3.3 core context";
    return false;
  }
  egl_context_ = c;
  backend_ = Backend::EglSurfaceless;
  return create_fbo(error);
}

bool Context::create_fbo(std::string* error) {
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenRenderbuffers(1, &color_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_, height_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width_, height_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    *error = "offscreen framebuffer incomplete";
    return false;
  }
  return true;
}

void Context::begin_frame(int* w, int* h) {
  if (fbo_) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  } else if (window_) {
    glfwGetFramebufferSize(window_, &width_, &height_);
  }
  *w = width_;
  *h = height_;
}

void Context::end_frame() {
  if (backend_ == Backend::GlfwWindow) {
    glfwSwapBuffers(window_);
    glfwPollEvents();
  } else if (window_) {
    glfwPollEvents();
  }
}

bool Context::should_close() const {
  return backend_ == Backend::GlfwWindow && window_ && glfwWindowShouldClose(window_);
}

std::vector<unsigned char> Context::read_pixels(int* w, int* h) const {
  *w = width_;
  *h = height_;
  std::vector<unsigned char> rgb(static_cast<size_t>(width_) * static_cast<size_t>(height_) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (!fbo_) glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  // OpenGL's rows go bottom-up; PNG's top-down.
  size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_ / 2; ++y) {
    unsigned char* a = rgb.data() + static_cast<size_t>(y) * row;
    unsigned char* b = rgb.data() + static_cast<size_t>(height_ - 1 - y) * row;
    for (size_t i = 0; i < row; ++i) std::swap(a[i], b[i]);
  }
  return rgb;
}

}  // namespace demo
