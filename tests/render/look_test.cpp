// The one look (web/look.json): what the renderer compiled in is the file
// the viewer bundles, and a malformed look names the key.

#include "app/render/look.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "app/common/json_node.h"

namespace cot::render {
namespace {

std::string look_file_text() {
  std::ifstream in(std::string(COTRANSPORT_SOURCE_DIR) + "/web/look.json");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Look, CompiledInIsTheFileTheViewerBundles) {
  const Look file = parse_look(look_file_text(), "web/look.json");
  const Look& compiled = look();
  EXPECT_EQ(compiled.payload, file.payload);
  EXPECT_EQ(compiled.path, file.path);
  EXPECT_EQ(compiled.arm_radius, file.arm_radius);
  EXPECT_EQ(compiled.gripper_edge, file.gripper_edge);
  EXPECT_EQ(compiled.grid_cells, file.grid_cells);
  EXPECT_EQ(compiled.grip, file.grip);
  EXPECT_EQ(compiled.grip_peak_length, file.grip_peak_length);
  EXPECT_EQ(compiled.load_colours, file.load_colours);
  // "#8fc7f5": 0x8f / 255 exactly, not rounded through a float literal.
  EXPECT_EQ(compiled.payload, Colour(0x8f / 255.0f, 0xc7 / 255.0f, 0xf5 / 255.0f));
}

TEST(Look, MalformedValuesNameTheirKey) {
  std::string text = look_file_text();
  const auto at = text.find("\"#8fc7f5\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "\"light blue\"");
  try {
    parse_look(text, "look.json");
    FAIL() << "a colour name was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("payload.color"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\"#rrggbb\", got \"light blue\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_look("{\"format\": \"cotransport.look/1\"}", "look.json"), InputError);
}

// The report's colours are the web page's alone, yet a broken one is refused here too.
TEST(Look, TheReportColoursAreChecked) {
  std::string text = look_file_text();
  const auto at = text.find("\"mean_color\": \"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find(',', at) - at, "\"mean_color\": \"teal\"");
  try {
    parse_look(text, "look.json");
    FAIL() << "a colour name was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("report.mean_color"), std::string::npos) << e.what();
  }
}

TEST(Look, TheLoadColourScaleHasBothEnds) {
  std::string text = look_file_text();
  const auto at = text.find("\"load_colors\": [");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find(']', at) - at + 1, "\"load_colors\": [\"#ffffff\"]");
  try {
    parse_look(text, "look.json");
    FAIL() << "a scale of one colour was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grip.load_colors"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cot::render
