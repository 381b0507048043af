#pragma once
// The render options as command-line options, in one place, so that
// `cotransport run` and `cotransport render` take the same set. The command
// line parser declares each spec and passes what it read to
// apply_render_option().

#include <string>
#include <vector>

#include "app/render/render.h"

namespace cot::render {

struct RenderOptionSpec {
  std::string name;     // "--size"
  std::string metavar;  // "WxH"; empty for a flag
  std::string help;     // one line, with the default
};

const std::vector<RenderOptionSpec>& render_option_specs();

// Applies the option `name` (one of render_option_specs()) with its text
// `value` (ignored for flags).
// @throws std::invalid_argument naming the option and the bad value.
void apply_render_option(RenderOptions& options, const std::string& name, const std::string& value);

}  // namespace cot::render
