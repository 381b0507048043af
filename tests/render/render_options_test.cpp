#include "app/render/render_options.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace cot::render {
namespace {

TEST(RenderOptions, DefaultsAreTheDocumentedOnes) {
  const RenderOptions o;
  EXPECT_TRUE(o.video);
  EXPECT_EQ(o.width, 1280);
  EXPECT_EQ(o.height, 720);
  EXPECT_EQ(o.fps, 30);
  EXPECT_EQ(o.speed, 10.0);
  EXPECT_EQ(o.samples, 4);
  EXPECT_EQ(o.egl_device, -1);
  EXPECT_FALSE(o.thrust_arrows);
  EXPECT_FALSE(o.grip_arrows);
  EXPECT_EQ(o.inset, InsetPlot::kError);
  EXPECT_EQ(o.plot_format, PlotFormat::kPng);
  EXPECT_TRUE(o.overlay);
  EXPECT_FALSE(o.view.has_value());
}

TEST(RenderOptions, ParsesTheFigureOptions) {
  RenderOptions o;
  apply_render_option(o, "--no-overlay", "");
  EXPECT_FALSE(o.overlay);
  for (const auto& [text, format] :
       {std::pair{"svg", PlotFormat::kSvg}, {"both", PlotFormat::kBoth}, {"png", PlotFormat::kPng}}) {
    apply_render_option(o, "--plot-format", text);
    EXPECT_EQ(o.plot_format, format) << text;
  }
  apply_render_option(o, "--view", "30,20,8");
  ASSERT_TRUE(o.view.has_value());
  EXPECT_EQ(o.view->azimuth, 30.0);
  EXPECT_EQ(o.view->elevation, 20.0);
  EXPECT_EQ(o.view->distance, 8.0);
  apply_render_option(o, "--view", "-135.5,-89.9,0.25");
  EXPECT_EQ(o.view->azimuth, -135.5);
  EXPECT_EQ(o.view->elevation, -89.9);
  EXPECT_EQ(o.view->distance, 0.25);
}

TEST(RenderOptions, ParsesEachOption) {
  RenderOptions o;
  apply_render_option(o, "--size", "640x480");
  apply_render_option(o, "--fps", "24");
  apply_render_option(o, "--speed", "2.5");
  apply_render_option(o, "--camera", "follow");
  apply_render_option(o, "--samples", "1");
  apply_render_option(o, "--codec", "vp9");
  apply_render_option(o, "--egl-device", "1");
  apply_render_option(o, "--no-video", "");
  apply_render_option(o, "--snapshot", "");
  apply_render_option(o, "--plots", "");
  apply_render_option(o, "--quiet", "");
  apply_render_option(o, "--thrust-arrows", "");
  apply_render_option(o, "--grip-arrows", "");
  apply_render_option(o, "--inset", "internal-force");
  EXPECT_EQ(o.width, 640);
  EXPECT_EQ(o.height, 480);
  EXPECT_EQ(o.fps, 24);
  EXPECT_EQ(o.speed, 2.5);
  EXPECT_EQ(o.camera, CameraMode::kFollow);
  EXPECT_EQ(o.samples, 1);
  EXPECT_EQ(o.codec, VideoCodec::kVp9);
  EXPECT_EQ(o.egl_device, 1);
  EXPECT_FALSE(o.video);
  EXPECT_TRUE(o.snapshot && o.plots && o.quiet && o.thrust_arrows && o.grip_arrows);
  EXPECT_EQ(o.inset, InsetPlot::kInternalForce);
  apply_render_option(o, "--inset", "error");
  EXPECT_EQ(o.inset, InsetPlot::kError);
}

TEST(RenderOptions, EverySpecIsUnderstood) {
  const auto sample_value = [](const RenderOptionSpec& spec) -> std::string {
    if (spec.metavar.empty()) return "";
    if (spec.name == "--size") return "320x240";
    if (spec.name == "--camera") return "overview";
    if (spec.name == "--codec") return "auto";
    if (spec.name == "--inset") return "internal-force";
    if (spec.name == "--plot-format") return "svg";
    if (spec.name == "--view") return "30,20,8";
    return "2";
  };
  for (const auto& spec : render_option_specs()) {
    RenderOptions o;
    EXPECT_NO_THROW(apply_render_option(o, spec.name, sample_value(spec))) << spec.name;
    EXPECT_FALSE(spec.help.empty()) << spec.name;
  }
}

TEST(RenderOptions, RejectsBadValuesNamingTheOption) {
  RenderOptions o;
  for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
           {"--size", "641x480"},    {"--size", "640"},       {"--size", "640x"},      {"--fps", "0"},
           {"--fps", "2.5"},         {"--speed", "0"},        {"--speed", "fast"},     {"--camera", "side"},
           {"--codec", "h265"},      {"--inset", "thrust"},   {"--samples", "0"},      {"--egl-device", "-1"},
           {"--plot-format", "pdf"}, {"--view", "30,20"},     {"--view", "30,20,8,1"}, {"--view", "30,90,8"},
           {"--view", "30,-90,8"},   {"--view", "30,20,0"},   {"--view", "30,20,-8"},  {"--view", "a,20,8"},
           {"--view", "30,,8"},      {"--view", "30,20,inf"}, {"--view", ""}}) {
    try {
      apply_render_option(o, name, value);
      ADD_FAILURE() << name << " " << value << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("'" + value + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(apply_render_option(o, "--colour", "red"), std::invalid_argument);
}

}  // namespace
}  // namespace cot::render
