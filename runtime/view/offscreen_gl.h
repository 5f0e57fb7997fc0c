// An OpenGL context without a window or a display, for rendering videos and screenshots headless: EGL on Mesa's
// surfaceless platform (software rendering with llvmpipe where there is no GPU), the same on every Linux machine
// with Debian's libegl1 and libgl1-mesa-dri, with or without X.
#pragma once

#include <memory>
#include <string>

namespace hmpc {

class OffscreenGl {
 public:
  /// Creates the context and makes it current on the calling thread; null and why when this machine has no
  /// offscreen OpenGL (the packages to install are named).
  static std::unique_ptr<OffscreenGl> Create(std::string* error);
  ~OffscreenGl();
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;

  /// The renderer's name as OpenGL reports it (for example "llvmpipe (LLVM 15.0.6, 256 bits)").
  const std::string& renderer() const { return renderer_; }

 private:
  OffscreenGl() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string renderer_;
};

}  // namespace hmpc
