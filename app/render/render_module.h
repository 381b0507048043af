#pragma once
// The boundary between `cotransport` and its renderer. The renderer needs
// EGL, OpenGL, OpenCV and libav, about 240 shared libraries that take most
// of a process's start-up to load, so it is built as a module of its own,
// cotransport-render.so beside the executable, which the command line opens
// the first time it renders (render_client.h). Commands that render nothing
// never load it. The module has one entry point, which takes a RenderCall
// and reports the outcome in it: no exception crosses the boundary.

#include <cstddef>
#include <filesystem>
#include <string>

#include "app/render/render_options.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

inline constexpr const char* kRenderModuleFile = "cotransport-render.so";
inline constexpr const char* kRenderEntryName = "cotransport_render_entry";

enum class RenderOutcome {
  kOk,
  kBadInput,  // bad options or an unusable trajectory: the user's to fix
  kFailed,    // the environment (no EGL display) or a step (the encoder, a write) failed
};

// The sizes of the types that cross the boundary, as each side was compiled:
// a module left from another build is refused rather than misread.
struct RenderAbi {
  std::size_t trajectory = sizeof(Trajectory);
  std::size_t options = sizeof(RenderOptions);
  std::size_t result = sizeof(RenderResult);
  bool operator==(const RenderAbi& other) const {
    return trajectory == other.trajectory && options == other.options && result == other.result;
  }
};

struct RenderCall {
  RenderAbi abi;  // first, so that the module can check it before reading anything else
  const Trajectory* trajectory = nullptr;
  std::filesystem::path out_dir;
  RenderOptions options;
  // Filled by the module.
  RenderOutcome outcome = RenderOutcome::kFailed;
  std::string error;
  RenderResult result;
};

using RenderEntry = void (*)(RenderCall& call);

}  // namespace cot::render
