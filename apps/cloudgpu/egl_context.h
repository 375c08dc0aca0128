// A headless OpenGL 4.3 core context through EGL: no window, no display server.
//
// Tried in order: each EGL device (EGL_EXT_device_enumeration: the NVIDIA driver's GPUs, and
// Mesa's software device), Mesa's surfaceless platform, the default display. The first that
// gives a 4.3 core context wins; `deviceIndex` >= 0 picks one device of the enumeration.
#pragma once
#include <string>

namespace cloudgpu {

class EglContext {
 public:
  explicit EglContext(int deviceIndex = -1);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// "GL_RENDERER (GL_VERSION)", e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (4.5 (Core Profile) Mesa 22.3.6)".
  const std::string& description() const { return description_; }
  /// How the display was reached: "device 0", "surfaceless", "default".
  const std::string& platform() const { return platform_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string description_, platform_;
};

}  // namespace cloudgpu
