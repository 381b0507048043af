#include "app/render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/render/gl.h"

namespace cot::render {
namespace {

std::string egl_error_text(EGLint error) {
  const char* name = "unknown EGL error";
  switch (error) {
    case EGL_SUCCESS:
      name = "EGL_SUCCESS";
      break;
    case EGL_NOT_INITIALIZED:
      name = "EGL_NOT_INITIALIZED";
      break;
    case EGL_BAD_ACCESS:
      name = "EGL_BAD_ACCESS";
      break;
    case EGL_BAD_ALLOC:
      name = "EGL_BAD_ALLOC";
      break;
    case EGL_BAD_ATTRIBUTE:
      name = "EGL_BAD_ATTRIBUTE";
      break;
    case EGL_BAD_CONFIG:
      name = "EGL_BAD_CONFIG";
      break;
    case EGL_BAD_CONTEXT:
      name = "EGL_BAD_CONTEXT";
      break;
    case EGL_BAD_DISPLAY:
      name = "EGL_BAD_DISPLAY";
      break;
    case EGL_BAD_MATCH:
      name = "EGL_BAD_MATCH";
      break;
    case EGL_BAD_PARAMETER:
      name = "EGL_BAD_PARAMETER";
      break;
    case EGL_BAD_SURFACE:
      name = "EGL_BAD_SURFACE";
      break;
    default:
      break;
  }
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(error));
  return std::string(name) + " (" + code + ")";
}

// One EGL call that returned failure, with the error EGL reported for it.
std::runtime_error egl_call_failed(const std::string& call) {
  return std::runtime_error(call + " failed: " + egl_error_text(eglGetError()));
}

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t length = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += length) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[length] == '\0' || p[length] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

template <typename Function>
Function egl_function(const char* name) {
  return reinterpret_cast<Function>(eglGetProcAddress(name));
}

bool renderer_is_software(const std::string& renderer) {
  for (const char* name : {"llvmpipe", "softpipe", "SwiftShader", "swrast", "Software Rasterizer"})
    if (renderer.find(name) != std::string::npos) return true;
  return false;
}

const EGLint kContextAttributes[] = {
    EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};

const char* const kHowToFix =
    "How to fix:\n"
    "  - install an EGL driver: Mesa renders on the CPU (Debian/Ubuntu: apt install libegl1 libegl-mesa0 "
    "libgl1-mesa-dri), or install the GPU vendor's driver;\n"
    "  - a GPU needs read and write access to /dev/dri/renderD* (add the user to the 'render' group; in a "
    "container, pass the device in, e.g. docker run --device /dev/dri);\n"
    "  - NVIDIA: libglvnd must find the vendor file 10_nvidia.json (usually in /usr/share/glvnd/egl_vendor.d/, or "
    "point __EGL_VENDOR_LIBRARY_FILENAMES at it), and a container needs NVIDIA_DRIVER_CAPABILITIES=graphics;\n"
    "  - pick another device with --egl-device N or COTRANSPORT_EGL_DEVICE=N;\n"
    "  - or skip rendering with --no-video.";

// Reads $COTRANSPORT_EGL_DEVICE: -1 when unset or empty.
int device_from_environment() {
  const char* text = std::getenv(kEglDeviceVariable);
  if (text == nullptr || *text == '\0') return -1;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 0 || value > 1000)
    throw std::invalid_argument(std::string(kEglDeviceVariable) + " must be a device index (0, 1, ...), got '" + text +
                                "'");
  return static_cast<int>(value);
}

struct Opened {
  EGLConfig config = nullptr;
  EGLContext context = EGL_NO_CONTEXT;
  std::string description;
  bool software = false;
};

// Initializes `display`, creates an OpenGL 3.3 core context on it and makes
// that current with no surface. @throws std::runtime_error naming the step.
Opened open_on_display(EGLDisplay display, const std::string& name, bool device_is_software) {
  if (display == EGL_NO_DISPLAY) throw egl_call_failed("getting the display");
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) throw egl_call_failed("eglInitialize");
  // The display stays initialized for the life of the process: EGL displays
  // are process-wide, and eglTerminate would pull it from under any other
  // context opened on the same device.
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context"))
    throw std::runtime_error("EGL " + std::to_string(major) + "." + std::to_string(minor) +
                             " display lacks EGL_KHR_surfaceless_context");
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw egl_call_failed("eglBindAPI(EGL_OPENGL_API)");

  const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint config_count = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &config_count) != EGL_TRUE)
    throw egl_call_failed("eglChooseConfig");
  if (config_count == 0) {
    // We draw into framebuffer objects, so a context without a config will do.
    if (!has_extension(extensions, "EGL_KHR_no_config_context"))
      throw std::runtime_error("eglChooseConfig found no OpenGL config, and EGL_KHR_no_config_context is missing");
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, kContextAttributes);
  if (context == EGL_NO_CONTEXT) throw egl_call_failed("eglCreateContext (OpenGL 3.3 core)");
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    const auto error = egl_call_failed("eglMakeCurrent (no surface)");
    eglDestroyContext(display, context);
    throw error;
  }
  GLint gl_major = 0, gl_minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &gl_major);
  glGetIntegerv(GL_MINOR_VERSION, &gl_minor);
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (renderer == nullptr || version == nullptr || gl_major * 10 + gl_minor < 33) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
    throw std::runtime_error("context reports OpenGL " + std::to_string(gl_major) + "." + std::to_string(gl_minor) +
                             ", 3.3 needed");
  }
  Opened opened;
  opened.config = config;
  opened.context = context;
  opened.software = device_is_software || renderer_is_software(renderer);
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  opened.description = name + " (" + (vendor ? vendor : "unknown vendor") + (opened.software ? ", software" : "") +
                       "), GL_RENDERER " + renderer + ", OpenGL " + version;
  return opened;
}

}  // namespace

EglContext EglContext::open(int device) {
  const int requested = device >= 0 ? device : device_from_environment();
  std::vector<std::string> tried;
  EGLDisplay display = EGL_NO_DISPLAY;
  std::optional<Opened> opened;
  const auto attempt = [&](EGLDisplay candidate, const std::string& name, bool software) {
    try {
      opened = open_on_display(candidate, name, software);
      display = candidate;
    } catch (const std::exception& e) {
      tried.push_back(name + ": " + e.what());
    }
    return opened.has_value();
  };

  // Client extensions; null when EGL itself cannot be loaded or is pre-1.5.
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const auto get_platform_display = egl_function<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  const auto query_devices = egl_function<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  const auto query_device_string = egl_function<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  const bool devices_supported = has_extension(client, "EGL_EXT_device_enumeration") &&
                                 has_extension(client, "EGL_EXT_platform_device") && get_platform_display &&
                                 query_devices && query_device_string;
  if (devices_supported) {
    EGLint count = 0;
    std::vector<EGLDeviceEXT> devices(16);
    if (query_devices(static_cast<EGLint>(devices.size()), devices.data(), &count) != EGL_TRUE) count = 0;
    devices.resize(static_cast<std::size_t>(count));
    const auto is_software = [&](int i) {
      return has_extension(query_device_string(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software");
    };
    const auto device_name = [&](int i) {
      std::string name = "EGL device " + std::to_string(i) + " of " + std::to_string(count);
      const char* drm = has_extension(query_device_string(devices[i], EGL_EXTENSIONS), "EGL_EXT_device_drm")
                            ? query_device_string(devices[i], EGL_DRM_DEVICE_FILE_EXT)
                            : nullptr;
      if (drm != nullptr) name += std::string(" ") + drm;
      return name;
    };
    const auto try_device = [&](int i) {
      return attempt(get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr), device_name(i),
                     is_software(i));
    };
    if (requested >= 0) {
      if (requested < count)
        try_device(requested);
      else
        tried.push_back("EGL device " + std::to_string(requested) + ": no such device, EGL lists " +
                        std::to_string(count));
    } else {
      // Hardware first: a GPU, when there is one, is what the user wants.
      for (int pass = 0; pass < 2 && !opened; ++pass)
        for (int i = 0; i < count && !opened; ++i)
          if (is_software(i) == (pass == 1)) try_device(i);
      if (count == 0) tried.push_back("EGL devices: eglQueryDevicesEXT found none");
    }
  } else {
    tried.push_back(client == nullptr ? "EGL devices: no EGL client extensions (is libEGL installed?)"
                                      : "EGL devices: EGL_EXT_device_enumeration or EGL_EXT_platform_device missing");
    if (requested >= 0)
      tried.push_back("EGL device " + std::to_string(requested) + ": cannot pick a device without device enumeration");
  }

  if (!opened && requested < 0) {
    if (has_extension(client, "EGL_MESA_platform_surfaceless") && get_platform_display)
      attempt(get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
              "Mesa surfaceless platform", false);
    else
      tried.push_back("Mesa surfaceless platform: EGL_MESA_platform_surfaceless missing");
    if (!opened) attempt(eglGetDisplay(EGL_DEFAULT_DISPLAY), "EGL default display", false);
  }

  if (!opened) {
    std::string message = "cannot open an OpenGL 3.3 core context through EGL. Tried:\n";
    for (const auto& line : tried) message += "  - " + line + "\n";
    throw EglUnavailableError(message + kHowToFix);
  }
  return EglContext(display, opened->config, opened->context, opened->description, opened->software);
}

EglContext::EglContext(void* display, void* config, void* context, std::string description, bool software)
    : display_(display),
      config_(config),
      context_(context),
      description_(std::move(description)),
      software_(software) {}

EglContext::EglContext(EglContext&& other) noexcept
    : display_(other.display_),
      config_(other.config_),
      context_(std::exchange(other.context_, nullptr)),
      description_(std::move(other.description_)),
      software_(other.software_) {}

EglContext::~EglContext() {
  if (context_ == nullptr) return;
  if (eglGetCurrentContext() == context_) release_current();
  eglDestroyContext(display_, context_);
}

EglContext EglContext::create_shared() const {
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw egl_call_failed("eglBindAPI(EGL_OPENGL_API)");
  const EGLContext shared = eglCreateContext(display_, config_, context_, kContextAttributes);
  if (shared == EGL_NO_CONTEXT) throw egl_call_failed("eglCreateContext (shared OpenGL 3.3 core)");
  return EglContext(display_, config_, shared, description_, software_);
}

void EglContext::make_current() const {
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw egl_call_failed("eglBindAPI(EGL_OPENGL_API)");
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE)
    throw egl_call_failed("eglMakeCurrent (no surface)");
}

void EglContext::release_current() const { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

}  // namespace cot::render
