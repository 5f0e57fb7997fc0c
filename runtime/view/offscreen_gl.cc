#include "runtime/view/offscreen_gl.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstdio>

namespace hmpc {
namespace {

std::string EglError(const char* what) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "%s failed (EGL error 0x%04x)", what, static_cast<unsigned>(eglGetError()));
  return buffer;
}

// Mesa's surfaceless platform needs neither X nor a GPU; a plain display is the fallback for other EGL drivers.
EGLDisplay OpenDisplay() {
  const auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display) {
    const EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) return display;
  }
  const EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) return display;
  return EGL_NO_DISPLAY;
}

}  // namespace

std::unique_ptr<OffscreenGl> OffscreenGl::Create(std::string* error) {
  const char* install = " (headless rendering needs Debian's libegl1, libegl-mesa0 and libgl1-mesa-dri)";
  const EGLDisplay display = OpenDisplay();
  if (display == EGL_NO_DISPLAY) {
    *error = "no offscreen OpenGL: " + EglError("eglInitialize") + install;
    return nullptr;
  }
  std::unique_ptr<OffscreenGl> gl(new OffscreenGl());
  gl->display_ = display;
  // MuJoCo renders into its own framebuffer object, so the context needs no surface; the attributes only pick a
  // desktop OpenGL configuration with a depth and stencil buffer.
  const EGLint attributes[] = {EGL_RED_SIZE,     8, EGL_GREEN_SIZE,      8,  EGL_BLUE_SIZE,           8,
                               EGL_ALPHA_SIZE,   8, EGL_DEPTH_SIZE,      24, EGL_STENCIL_SIZE,        8,
                               EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, attributes, &config, 1, &configs) || configs < 1) {
    *error = "no offscreen OpenGL: " + EglError("eglChooseConfig") + install;
    return nullptr;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    *error = "no offscreen OpenGL: " + EglError("eglBindAPI(EGL_OPENGL_API)") + install;
    return nullptr;
  }
  const EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) {
    *error = "no offscreen OpenGL: " + EglError("eglCreateContext") + install;
    return nullptr;
  }
  gl->context_ = context;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    *error = "no offscreen OpenGL: " + EglError("eglMakeCurrent (surfaceless)") + install;
    return nullptr;
  }
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  gl->renderer_ = renderer ? renderer : "unknown";
  return gl;
}

OffscreenGl::~OffscreenGl() {
  if (!display_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_) eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

}  // namespace hmpc
