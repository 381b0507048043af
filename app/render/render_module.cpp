// The entry point of cotransport-render.so (render_module.h): the only
// symbol the module exports.

#include "app/render/render_module.h"

#include <stdexcept>

#include "app/common/json_node.h"
#include "app/render/render.h"

extern "C" __attribute__((visibility("default"))) void cotransport_render_entry(cot::render::RenderCall& call) {
  using cot::render::RenderOutcome;
  if (!(call.abi == cot::render::RenderAbi{})) {
    call.outcome = RenderOutcome::kFailed;
    call.error = std::string(cot::render::kRenderModuleFile) + " is from another build of cotransport (rebuild it)";
    return;
  }
  try {
    call.result = cot::render::render_trajectory(*call.trajectory, call.out_dir, call.options);
    call.outcome = RenderOutcome::kOk;
  } catch (const std::invalid_argument& e) {
    call.outcome = RenderOutcome::kBadInput;
    call.error = e.what();
  } catch (const cot::InputError& e) {
    call.outcome = RenderOutcome::kBadInput;
    call.error = e.what();
  } catch (const std::exception& e) {
    call.outcome = RenderOutcome::kFailed;
    call.error = e.what();
  }
}
