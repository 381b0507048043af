#include "app/render/render_client.h"

#include <dlfcn.h>

#include <stdexcept>
#include <string>

#include "app/common/json_node.h"
#include "app/render/render_module.h"

namespace cot::render {
namespace {

// The module sits beside the executable that runs (the build folder, or
// wherever both were installed), not wherever the working directory is.
std::filesystem::path module_path() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error)
    throw std::runtime_error("render: cannot find the running executable (/proc/self/exe): " + error.message());
  return executable.parent_path() / kRenderModuleFile;
}

// Opened once and kept for the whole process: Mesa and OpenCV do not expect
// to be unloaded.
RenderEntry entry() {
  static const RenderEntry loaded = [] {
    const std::filesystem::path path = module_path();
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw std::runtime_error(std::string("render: cannot load the renderer: ") + ::dlerror());
    void* symbol = ::dlsym(handle, kRenderEntryName);
    if (!symbol) throw std::runtime_error("render: " + path.string() + " has no " + kRenderEntryName);
    return reinterpret_cast<RenderEntry>(symbol);
  }();
  return loaded;
}

}  // namespace

RenderResult render_in_module(const Trajectory& trajectory, const std::filesystem::path& out_dir,
                              const RenderOptions& options) {
  RenderCall call;
  call.trajectory = &trajectory;
  call.out_dir = out_dir;
  call.options = options;
  entry()(call);
  switch (call.outcome) {
    case RenderOutcome::kOk:
      return std::move(call.result);
    case RenderOutcome::kBadInput:
      throw InputError(call.error);
    case RenderOutcome::kFailed:
      break;
  }
  throw std::runtime_error(call.error);
}

}  // namespace cot::render
