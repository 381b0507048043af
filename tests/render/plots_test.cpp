#include "app/render/plots.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/render/chart.h"
#include "app/render/chart_svg.h"
#include "app/render/error_history.h"
#include "tests/render/effects_team_trajectory.h"
#include "tests/render/loads_team_trajectory.h"
#include "tests/render/render_test_support.h"
#include "tests/render/xml_reader.h"

namespace cot::render {
namespace {

// Pixels close to a colour (BGR), e.g. a series' line.
int pixels_near(const cv::Mat& image, const cv::Scalar& colour, int tolerance = 30) {
  cv::Mat mask;
  cv::inRange(image, colour - cv::Scalar::all(tolerance), colour + cv::Scalar::all(tolerance), mask);
  return cv::countNonZero(mask);
}

TEST(Plots, WritesThreeReadablePicturesForAnIdealRunWithoutLoads) {
  const test::ScratchDir dir;
  const auto files = write_plots(test::box_team_trajectory(), dir.path());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].filename(), "box-team.position.png");
  EXPECT_EQ(files[1].filename(), "box-team.orientation.png");
  EXPECT_EQ(files[2].filename(), "box-team.error.png");
  for (const auto& file : files) {
    const cv::Mat image = cv::imread(file.string());
    ASSERT_FALSE(image.empty()) << file;
    EXPECT_EQ(image.cols, 1500);
    EXPECT_EQ(image.rows, 900);
    // Ink for axes and labels: thousands of dark pixels.
    EXPECT_GT(pixels_near(image, cv::Scalar(40, 40, 40), 40), 2000) << file;
  }
  EXPECT_EQ(test::folder_entries(dir.path()).size(), 3u);  // no temporary files left
}

TEST(Plots, PositionPlotDrawsEachCoordinateInItsColour) {
  const cv::Mat image = draw_chart(position_chart(test::box_team_trajectory()));
  for (const cv::Scalar& colour : {cv::Scalar(189, 114, 0), cv::Scalar(25, 83, 217), cv::Scalar(32, 177, 237)})
    EXPECT_GT(pixels_near(image, colour), 500) << colour;
}

TEST(Plots, ErrorAxisSpansTheRunAndThePrediction) {
  Trajectory trajectory = test::box_team_trajectory();
  trajectory.summary.predicted_error_norm = 0.0004;
  const ErrorHistory history = error_history(trajectory);
  EXPECT_LE(history.axis_low, 0.0004);
  EXPECT_GE(history.axis_high, history.error_norm.front());
  EXPECT_LE(std::log10(history.axis_high / history.axis_low), kMaxDecades + 1e-9);
}

// The box team with its centre of mass off the middle (so that rho_o is not
// zero), robot 3 off from t = 8 s, and gripper loads.
constexpr double kOffTime = 8.0;
Trajectory off_fault_trajectory() {
  Trajectory trajectory = test::with_loads(test::box_team_trajectory());
  trajectory.name = "off-team";
  trajectory.geometry.payload_com = Vec3(0.1, 0.05, 0.0);
  trajectory.geometry.thrust_limit = Vec3(0.7, 0.5, 0.3);
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    const bool off = trajectory.t[k] >= kOffTime - 1e-9;
    trajectory.robot_forces[k] = {{0.2, 0.0, 0.0}, {0.0, 0.3, 0.0}, {0.0, 0.0, 0.4}, Vec3::Zero()};
    trajectory.robot_states.push_back(
        {0, 0, 0, static_cast<std::uint8_t>(off ? RobotState::kOff : RobotState::kActive)});
    trajectory.robot_clipped.push_back({0, 0, 0, 0});
  }
  EffectsSummary effects;
  effects.in_force = {"thrust_limit", "faults"};
  effects.faults = {{3, "off", kOffTime, kOffTime}};
  effects.robots.assign(4, RobotThrust{});
  trajectory.summary.effects = effects;
  // As the theory gives it after the fault: |rho_A|/|A| over robots 0-2 (below).
  trajectory.summary.predicted_error_norm = std::hypot(-0.1, 0.17);
  return trajectory;
}

// The series whose legend label is `label`, or null.
const ChartSeries* labelled(const ChartSpec& chart, const std::string& label) {
  for (const auto& s : chart.series)
    if (s.label == label) return &s;
  return nullptr;
}

TEST(Plots, AddsTheLoadsAndEachRobotsThrustWhereTheRunHasThem) {
  const test::ScratchDir dir;
  const auto files = write_plots(off_fault_trajectory(), dir.path());
  std::vector<std::string> names;
  for (const auto& file : files) names.push_back(file.filename().string());
  const std::vector<std::string> expected = {
      "off-team.position.png",       "off-team.orientation.png", "off-team.error.png",
      "off-team.internal-force.png", "off-team.grip-force.png",  "off-team.thrust-0.png",
      "off-team.thrust-1.png",       "off-team.thrust-2.png",    "off-team.thrust-3.png"};
  EXPECT_EQ(names, expected);
  for (const auto& file : files) EXPECT_FALSE(cv::imread(file.string()).empty()) << file;
  // Loads without effects: no thrust plots.
  const auto loads_only = run_plots(test::loads_team_trajectory());
  ASSERT_EQ(loads_only.size(), 3u + 1u + 1u);
  EXPECT_EQ(loads_only.back().kind, "grip-force");
}

// The loads team grown to `robots` robots, robot i's grip force i + 1 N
// along x at every frame but robot 1's, which rises from 0 to 2·robots N.
Trajectory loads_team_of(std::size_t robots) {
  Trajectory trajectory = test::loads_team_trajectory();
  trajectory.geometry.robot_positions.resize(robots, Vec3::Zero());
  trajectory.summary.loads->robots.resize(robots);
  const double end = trajectory.t.back();
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    trajectory.grip_forces[k].resize(robots);
    for (std::size_t i = 0; i < robots; ++i) trajectory.grip_forces[k][i] = Vec3(double(i) + 1.0, 0.0, 0.0);
    trajectory.grip_forces[k][1] = Vec3(2.0 * double(robots) * trajectory.t[k] / end, 0.0, 0.0);
  }
  return trajectory;
}

TEST(Plots, OneGripForceFigureHasALineNamedForEachRobotUpToTwelve) {
  Trajectory trajectory = loads_team_of(kMaxRobotLines);
  trajectory.summary.loads->robots[4].predicted_grip_force = Vec3(0.0, 3.0, 4.0);
  const auto plots = run_plots(trajectory);
  EXPECT_EQ(std::count_if(plots.begin(), plots.end(), [](const Plot& p) { return p.kind.rfind("grip-force", 0) == 0; }),
            1);
  const ChartSpec chart = grip_force_chart(trajectory);
  // A line per robot named in the legend, then robot 4's prediction dashed in
  // its colour, and the legend's key for the dashes.
  ASSERT_EQ(chart.series.size(), kMaxRobotLines + 2);
  for (std::size_t i = 0; i < kMaxRobotLines; ++i) {
    EXPECT_EQ(chart.series[i].label, "robot " + std::to_string(i));
    EXPECT_EQ(chart.series[i].y.back(), trajectory.grip_forces.back()[i].norm()) << i;
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(chart.series[i].color, chart.series[j].color) << i << " " << j;
  }
  const ChartSeries& predicted = chart.series[kMaxRobotLines];
  EXPECT_EQ(predicted.y, std::vector<double>({5.0, 5.0}));
  EXPECT_EQ(predicted.color, chart.series[4].color);
  EXPECT_GT(predicted.dash, 0.0);
  EXPECT_TRUE(chart.series.back().x.empty());
  EXPECT_NE(chart.series.back().label.find("predicted"), std::string::npos);
  EXPECT_NE(chart.title.find("each robot's grip force"), std::string::npos) << chart.title;
  // Every robot's line in the picture, and the legend beside them.
  const cv::Mat image = draw_chart(chart);
  for (std::size_t i = 0; i < kMaxRobotLines; ++i)
    EXPECT_GT(pixels_near(image, chart.series[i].color, 12), 100) << "robot " << i;
}

TEST(Plots, ThirteenRobotsGripForcesAreTheirEnvelopeAndTheHighestPeak) {
  const Trajectory trajectory = loads_team_of(kMaxRobotLines + 1);
  const ChartSpec chart = grip_force_chart(trajectory);
  ASSERT_EQ(chart.series.size(), 4u);
  EXPECT_EQ(chart.series[0].label, "max over the robots");
  EXPECT_EQ(chart.series[1].label, "median");
  EXPECT_EQ(chart.series[2].label, "min");
  // Robot 1 rises from 0 to 26 N past the others' 1..13 N: at the first
  // frame the team is {0, 1, 3, 4, ..., 13} N, at the last {1, 3, ..., 13, 26} N.
  EXPECT_EQ(chart.series[0].y.front(), 13.0);
  EXPECT_EQ(chart.series[1].y.front(), 7.0);
  EXPECT_EQ(chart.series[2].y.front(), 0.0);
  EXPECT_EQ(chart.series[0].y.back(), 26.0);
  EXPECT_EQ(chart.series[1].y.back(), 8.0);
  EXPECT_EQ(chart.series[2].y.back(), 1.0);
  std::vector<double> robot_1;
  for (const auto& forces : trajectory.grip_forces) robot_1.push_back(forces[1].norm());
  EXPECT_EQ(chart.series[3].label, "robot 1, the highest peak");
  EXPECT_EQ(chart.series[3].y, robot_1);
  EXPECT_NE(chart.title.find("grip force over 13 robots"), std::string::npos) << chart.title;
}

TEST(Plots, InternalAndGripForcesAreTheFramesOwnFromZero) {
  Trajectory trajectory = off_fault_trajectory();
  trajectory.summary.loads->robots[2].predicted_grip_force = Vec3(0.0, 0.3, 0.4);
  const ChartSpec internal = internal_force_chart(trajectory);
  ASSERT_FALSE(internal.series.empty());
  EXPECT_EQ(internal.series[0].y, trajectory.internal_force);
  EXPECT_EQ(internal.y_low, 0.0);
  EXPECT_NEAR(internal.y_high, 1.08 * 0.7, 0.01);  // 0.4 + 0.3 sin, peak 0.7 within the 20 s
  const ChartSpec grip = grip_force_chart(trajectory);
  // |F_2| = |(0, 0.6, 0.2)| at every frame, against its prediction |(0, 0.3, 0.4)| = 0.5 N,
  // the only one predicted; then the legend's key for the dashes.
  ASSERT_EQ(grip.series.size(), 4u + 1u + 1u);
  for (const double y : grip.series[2].y) EXPECT_NEAR(y, std::sqrt(0.4), 1e-12);
  EXPECT_EQ(grip.series[4].y, std::vector<double>({0.5, 0.5}));
  EXPECT_EQ(grip.series[4].color, grip.series[2].color);
  EXPECT_GT(grip.series[4].dash, 0.0);
  EXPECT_EQ(grip.y_low, 0.0);
}

TEST(Plots, ThrustIsInTheRobotsOwnFrameAgainstItsLimits) {
  Trajectory trajectory = off_fault_trajectory();
  // Robot 1 turned 90° about z in the payload, which turns 60° about z over
  // the run: at the last frame f_B = Rz(−90°)·Rz(−60°)·f_W = Rz(−150°)·f_W,
  // and Rz(a)·(0, 0.3, 0) = 0.3·(−sin a, cos a, 0).
  trajectory.geometry.robot_orientations.assign(4, Eigen::Quaterniond::Identity());
  trajectory.geometry.robot_orientations[1] = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  const ChartSpec chart = thrust_chart(trajectory, 1);
  ASSERT_GE(chart.series.size(), 3u);
  const double a = -150.0 * M_PI / 180.0;
  EXPECT_NEAR(chart.series[0].y.back(), -0.3 * std::sin(a), 1e-12);
  EXPECT_NEAR(chart.series[1].y.back(), 0.3 * std::cos(a), 1e-12);
  EXPECT_NEAR(chart.series[2].y.back(), 0.0, 1e-12);
  // At the first frame the payload is not turned yet: Rz(−90°)·(0, 0.3, 0) = (0.3, 0, 0).
  EXPECT_NEAR(chart.series[0].y.front(), 0.3, 1e-12);
  EXPECT_NEAR(chart.series[1].y.front(), 0.0, 1e-12);
  // ±limit per axis, dashed, the first of each pair named.
  ASSERT_EQ(chart.series.size(), 3u + 6u);
  for (int axis = 0; axis < 3; ++axis) {
    const double limit = trajectory.geometry.thrust_limit.value()[axis];
    EXPECT_EQ(chart.series[3 + 2 * axis].y.front(), limit);
    EXPECT_EQ(chart.series[4 + 2 * axis].y.front(), -limit);
    EXPECT_GT(chart.series[3 + 2 * axis].dash, 0.0);
  }
  EXPECT_NE(chart.title.find("against its limits"), std::string::npos) << chart.title;
  EXPECT_LE(chart.y_low, -0.7);
  EXPECT_GE(chart.y_high, 0.7);
}

TEST(Plots, AnOffFaultsErrorPlotDrawsEachPredictionOverItsTimeAndMarksTheFault) {
  const Trajectory trajectory = off_fault_trajectory();
  const ChartSpec chart = error_chart(trajectory);
  // By hand: rho_o = sum(p_i) - 4·O = -4·(0.1, 0.05, 0), so |rho_o|/N = |(0.1, 0.05)|;
  // robots 0-2: (0, 0.66, 0) - 3·(0.1, 0.05, 0) = (-0.3, 0.51, 0), over 3: |(-0.1, 0.17)|.
  const ChartSeries* before = labelled(chart, "predicted |e_o*| = |rho_o|/N");
  const ChartSeries* after = labelled(chart, "predicted |e_o*| = |rho_A|/|A|");
  ASSERT_NE(before, nullptr);
  ASSERT_NE(after, nullptr);
  EXPECT_EQ(before->x, std::vector<double>({0.0, kOffTime}));
  EXPECT_EQ(after->x, std::vector<double>({kOffTime, 20.0}));
  EXPECT_NEAR(before->y.front(), std::hypot(0.1, 0.05), 1e-12);
  EXPECT_NEAR(after->y.front(), std::hypot(-0.1, 0.17), 1e-12);
  EXPECT_NE(before->color, after->color);
  // The fault's time marked, in the off colour, with its label.
  const auto fault = std::find_if(chart.marks.begin(), chart.marks.end(),
                                  [](const ChartMark& m) { return m.label.find("robot 3 off") != std::string::npos; });
  ASSERT_NE(fault, chart.marks.end());
  EXPECT_EQ(fault->x, kOffTime);
  // Without faults, one prediction over the whole run, named for the whole team.
  const ChartSpec ideal = error_chart(test::box_team_trajectory());
  const ChartSeries* whole = labelled(ideal, "predicted |e_o*| = |rho_o|/N");
  ASSERT_NE(whole, nullptr);
  EXPECT_EQ(whole->x, std::vector<double>({0.0, 20.0}));
  EXPECT_EQ(labelled(ideal, "predicted |e_o*| = |rho_A|/|A|"), nullptr);
}

TEST(Plots, NoPredictionWhileARobotIsStuck) {
  // effects_team: robots 0 stuck and 3 off from t = 2 s: the whole team's
  // prediction before, none after.
  const auto spans = prediction_spans(test::effects_team_trajectory());
  ASSERT_EQ(spans.size(), 1u);
  EXPECT_EQ(spans[0].from, 0.0);
  EXPECT_EQ(spans[0].to, test::kFaultTime);
  EXPECT_TRUE(spans[0].whole_team);
}

TEST(Plots, SvgFormatWritesTheSamePlotsAsVectorsBesideOrInsteadOfPng) {
  const test::ScratchDir dir;
  const std::filesystem::path svg_dir = dir.path() / "svg", both_dir = dir.path() / "both";
  std::filesystem::create_directories(svg_dir);
  std::filesystem::create_directories(both_dir);
  const Trajectory trajectory = off_fault_trajectory();
  const auto svgs = write_plots(trajectory, svg_dir, PlotFormat::kSvg);
  const auto both = write_plots(trajectory, both_dir, PlotFormat::kBoth);
  const std::size_t plots = run_plots(trajectory).size();
  ASSERT_EQ(svgs.size(), plots);
  ASSERT_EQ(both.size(), 2 * plots);
  EXPECT_EQ(both[0].filename(), "off-team.position.png");
  EXPECT_EQ(both[1].filename(), "off-team.position.svg");
  for (const auto& file : svgs) {
    EXPECT_EQ(file.extension(), ".svg");
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(test::XmlReader::parse(text)) << file;
  }
  EXPECT_EQ(test::folder_entries(svg_dir).size(), plots);  // no PNG, no temporary files
  // The error plot's fault mark and label reach the SVG.
  std::ifstream in(svg_dir / "off-team.error.svg");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const test::XmlElement root = test::XmlReader::parse(text);
  std::vector<std::string> texts;
  for (const auto* t : root.all("text")) texts.push_back(t->text);
  EXPECT_NE(std::find(texts.begin(), texts.end(), "predicted |e_o*| = |rho_A|/|A|"), texts.end());
  EXPECT_NE(std::find(texts.begin(), texts.end(), "robot 3 off at 8 s"), texts.end());
}

TEST(Plots, ALongTitleIsShortenedToFitInsteadOfCutOnBothSides) {
  Trajectory trajectory = test::box_team_trajectory();
  trajectory.title =
      "Six Astrobee robots at random on the box with thrust limits, 1 cm sensing noise and a robot off at 60 s";
  const ChartSpec chart = error_chart(trajectory);
  const ChartAxes axes = chart_axes(chart);
  const ChartText title = axes.title();
  // The run's name is cut; what the chart shows, after it, is kept whole.
  const std::string shows = "...: distance to target";
  ASSERT_GT(title.text.size(), shows.size());
  EXPECT_EQ(title.text.substr(title.text.size() - shows.size()), shows) << title.text;
  const std::size_t kept = title.text.size() - shows.size();
  EXPECT_GT(kept, 20u) << title.text;  // most of the name still there
  EXPECT_EQ(chart.title.compare(0, kept, title.text, 0, kept), 0);
  const int width = text_size(title.text, title.font, title.weight).width;
  EXPECT_GE(title.origin.x, 0);
  EXPECT_LE(title.origin.x + width, chart.size.width);
  // In the picture: no ink at either edge of the title's rows.
  const cv::Mat image = draw_chart(chart);
  const cv::Mat band = image(cv::Rect(0, 0, image.cols, axes.plot().y - 2));
  for (const int x : {0, 1, 2, image.cols - 3, image.cols - 2, image.cols - 1})
    EXPECT_EQ(pixels_near(band.col(x), cv::Scalar(40, 40, 40), 60), 0) << "column " << x;
  // A title that fits stays whole, centred over the plot.
  const ChartText short_title = chart_axes(error_chart(test::box_team_trajectory())).title();
  EXPECT_EQ(short_title.text, "Box, four robots: distance to target");
}

// A moving target's error plot says what the error is measured to: r(t),
// which error_history takes frame by frame.
TEST(Plots, AMovingTargetsErrorIsToTheReference) {
  Trajectory trajectory = test::box_team_trajectory();
  EXPECT_EQ(error_chart(trajectory).title.find("r(t)"), std::string::npos);
  trajectory.reference = Reference{"linear", {}};
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k)
    trajectory.reference_position.push_back(trajectory.payload_position[k] + Vec3(0.0, 0.0, 0.25));
  const ChartSpec chart = error_chart(trajectory);
  EXPECT_NE(chart.title.find("distance to the reference r(t)"), std::string::npos) << chart.title;
  // |e_o| = 0.25 m at every frame: to r(t), not to the fixed target.
  for (const double e : chart.series.front().y) EXPECT_NEAR(e, 0.25, 1e-12);
}

TEST(Chart, TextTooWideForTheFrameIsCutWithAnEllipsis) {
  const std::string title = "Six Astrobee robots at random on the box: thrust limits, 1 cm sensing noise — swept";
  EXPECT_EQ(fit_text("short", 0.7, FontWeight::kBold, 400), "short");
  const std::string cut = fit_text(title, 0.7, FontWeight::kBold, 400);
  EXPECT_LE(text_size(cut, 0.7, FontWeight::kBold).width, 400);
  ASSERT_GT(cut.size(), 3u);
  EXPECT_EQ(cut.substr(cut.size() - 3), "...");
  EXPECT_EQ(title.compare(0, cut.size() - 3, cut, 0, cut.size() - 3), 0) << cut;
  // Cut at a character boundary: the em dash's bytes are all kept or all
  // dropped; and the longest start that fits, as cutting one character at a
  // time from the end finds it.
  for (int width = 300; width < 700; width += 7) {
    const std::string c = fit_text(title, 0.7, FontWeight::kBold, width);
    ASSERT_NE(c, title) << width;  // the title is wider than any of these
    const std::size_t kept = c.size() - 3;
    if (kept > 0) {
      EXPECT_NE(static_cast<unsigned char>(title[kept]) & 0xC0, 0x80) << width;
    }
    std::size_t longest = title.size();
    while (longest > 0 && ((static_cast<unsigned char>(title[longest]) & 0xC0) == 0x80 ||
                           text_size(title.substr(0, longest) + "...", 0.7, FontWeight::kBold).width > width))
      --longest;
    while (longest > 0 && (title[longest - 1] == ' ' || title[longest - 1] == ',' || title[longest - 1] == ':'))
      --longest;  // the spaces and punctuation before the cut are left out
    EXPECT_EQ(kept, longest) << width;
  }
  EXPECT_EQ(fit_text(title, 0.7, FontWeight::kBold, 1), "...");
}

TEST(Chart, TicksAreRoundNumbersCoveringTheRange) {
  const auto ticks = nice_ticks(-0.13, 2.71, 6);
  ASSERT_FALSE(ticks.empty());
  EXPECT_DOUBLE_EQ(ticks.front(), 0.0);
  EXPECT_DOUBLE_EQ(ticks.back(), 2.5);
  EXPECT_DOUBLE_EQ(ticks[1] - ticks[0], 0.5);
  EXPECT_EQ(tick_label(0.5, 0.5), "0.5");
  EXPECT_EQ(tick_label(-2.0, 1.0), "-2");
  EXPECT_EQ(tick_label(1e-14, 0.5), "0");
}

}  // namespace
}  // namespace cot::render
