#pragma once
// The render options (app/render/render_options.h) on a command line:
// `run` and `render` declare the same set through this.

#include <map>
#include <string>

#include "app/cli/args.h"
#include "app/render/render_options.h"
#include "app/trajectory/trajectory.h"

namespace cot::cli {

class RenderArgs {
 public:
  // Declares every render option on `parser`. The parser writes into this
  // object, so it must live until the parse is done.
  void declare(ArgParser& parser);

  // The options as given, on top of the defaults.
  // @throws UsageError naming the option and its bad value.
  render::RenderOptions options() const;

 private:
  // std::map: the parser keeps pointers to the values.
  std::map<std::string, std::string> values_;
  std::map<std::string, bool> flags_;
};

// Renders what `options` ask for, through the render module, and prints one
// line per file written.
void render_and_report(const Trajectory& trajectory, const std::string& out_dir, const render::RenderOptions& options);

}  // namespace cot::cli
