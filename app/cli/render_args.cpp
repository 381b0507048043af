#include "app/cli/render_args.h"

#include <cstdio>
#include <stdexcept>

#include "app/common/printable.h"
#include "app/render/render_client.h"

namespace cot::cli {
namespace {

// No command-line argument can hold a NUL byte, so this marks "not given".
const std::string kNotGiven(1, '\0');

}  // namespace

void RenderArgs::declare(ArgParser& parser) {
  for (const auto& spec : render::render_option_specs()) {
    if (spec.metavar.empty()) {
      parser.flag(spec.name, &flags_[spec.name], spec.help);
    } else {
      values_[spec.name] = kNotGiven;
      parser.option(spec.name, &values_[spec.name], spec.metavar, spec.help);
    }
  }
}

render::RenderOptions RenderArgs::options() const {
  render::RenderOptions options;
  try {
    for (const auto& [name, given] : flags_)
      if (given) render::apply_render_option(options, name, "");
    for (const auto& [name, value] : values_)
      if (value != kNotGiven) render::apply_render_option(options, name, value);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return options;
}

void render_and_report(const Trajectory& trajectory, const std::string& out_dir, const render::RenderOptions& options) {
  if (!render::renders_anything(options)) return;
  const render::RenderResult result = render::render_in_module(trajectory, out_dir, options);
  if (!result.video_codec.empty())
    std::printf("  video           %s, %lld frames in %.1f s\n", result.video_codec.c_str(), result.frames,
                result.seconds);
  for (const auto& file : result.written) std::printf("  wrote           %s\n", printable(file.string()).c_str());
}

}  // namespace cot::cli
