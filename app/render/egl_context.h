#pragma once
// An OpenGL 3.3 core context with no window, through EGL. Context creation
// is kept apart from drawing: nothing else in render/ includes EGL.
//
// Displays are tried in this order: each EGL device (EGL_EXT_platform_device,
// hardware before software), Mesa's surfaceless platform, the default
// display. An explicitly requested device is the only one tried.

#include <stdexcept>
#include <string>

namespace cot::render {

// No EGL display gave a usable context. what() lists every attempt and how
// to fix the machine.
class EglUnavailableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Environment variable that picks an EGL device when no option does.
inline constexpr const char* kEglDeviceVariable = "COTRANSPORT_EGL_DEVICE";

class EglContext {
 public:
  // Opens a context and makes it current on the calling thread.
  // `device`: an EGL device index, or -1 for $COTRANSPORT_EGL_DEVICE when
  // set, else the first display that works.
  // @throws EglUnavailableError when none works, std::invalid_argument when
  // $COTRANSPORT_EGL_DEVICE is not a device index.
  static EglContext open(int device);

  // A second context on the same display that shares buffers and sync
  // objects with this one, for another thread. Not made current.
  EglContext create_shared() const;

  EglContext(EglContext&& other) noexcept;
  EglContext& operator=(EglContext&& other) = delete;
  EglContext(const EglContext&) = delete;
  ~EglContext();

  // @throws std::runtime_error with the EGL error.
  void make_current() const;
  void release_current() const;

  // e.g. "EGL device 0 of 1 (Mesa Project, software), GL_RENDERER llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core
  // Profile) Mesa 22.3.6"
  const std::string& description() const { return description_; }
  // True for a rasterizer that runs on the CPU (llvmpipe, softpipe, SwiftShader).
  bool software() const { return software_; }

 private:
  EglContext(void* display, void* config, void* context, std::string description, bool software);

  void* display_ = nullptr;
  void* config_ = nullptr;
  void* context_ = nullptr;
  std::string description_;
  bool software_ = false;
};

}  // namespace cot::render
