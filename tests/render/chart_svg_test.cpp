// The SVG back end of the charts: valid XML (read back by a strict reader),
// text escaped, and the same chart as the PNG: every series' points, the
// title and the marks come from the one layout.

#include "app/render/chart_svg.h"

#include <gtest/gtest.h>

#include <sstream>

#include "tests/render/xml_reader.h"

namespace cot::render {
namespace {

ChartSpec sample_chart() {
  ChartSpec chart;
  chart.title = "Box <&> \"quoted\" 'team': position";
  chart.x_label = "time (s)";
  chart.y_label = "x & y (m)";
  chart.x_low = 0.0;
  chart.x_high = 10.0;
  chart.y_low = -1.0;
  chart.y_high = 1.0;
  ChartSeries wave;
  for (int k = 0; k <= 100; ++k) {
    wave.x.push_back(0.1 * k);
    wave.y.push_back(std::sin(0.3 * k));
  }
  wave.color = cv::Scalar(189, 114, 0);
  wave.label = "x < 1 & y > -1";
  ChartSeries level;
  level.x = {0.0, 10.0};
  level.y = {0.5, 0.5};
  level.color = cv::Scalar(60, 140, 30);
  level.dash = 10.0;
  chart.series = {wave, level};
  chart.marks = {{4.0, cv::Scalar(60, 60, 60), "robot 3 off at 4 s"}};
  return chart;
}

std::vector<cv::Point2d> points_of(const std::string& attribute) {
  std::vector<cv::Point2d> points;
  std::istringstream in(attribute);
  std::string pair;
  while (in >> pair) {
    const auto comma = pair.find(',');
    points.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
  }
  return points;
}

std::vector<std::string> texts_of(const test::XmlElement& svg) {
  std::vector<std::string> texts;
  for (const auto* text : svg.all("text")) texts.push_back(text->text);
  return texts;
}

bool contains(const std::vector<std::string>& texts, const std::string& text) {
  return std::find(texts.begin(), texts.end(), text) != texts.end();
}

TEST(ChartSvg, IsValidXmlWithItsTextEscaped) {
  const ChartSpec chart = sample_chart();
  const std::string svg = chart_svg(chart);
  const test::XmlElement root = test::XmlReader::parse(svg);  // throws where the XML is broken
  EXPECT_EQ(root.name, "svg");
  EXPECT_EQ(root.attributes.at("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(root.attributes.at("width"), "1500");
  EXPECT_EQ(root.attributes.at("height"), "900");
  ASSERT_EQ(root.all("title").size(), 1u);
  EXPECT_EQ(root.all("title")[0]->text, chart.title);  // read back as written: escaped, then decoded
  const auto texts = texts_of(root);
  EXPECT_TRUE(contains(texts, chart.title));
  EXPECT_TRUE(contains(texts, "x & y (m)"));
  EXPECT_TRUE(contains(texts, "x < 1 & y > -1"));  // the legend
  EXPECT_TRUE(contains(texts, "robot 3 off at 4 s"));
  EXPECT_TRUE(contains(texts, "time (s)"));
  // Not escaped, the title would not parse.
  EXPECT_EQ(svg.find("<&>"), std::string::npos);
}

TEST(ChartSvg, TheStrictReaderRefusesBrokenXml) {
  for (const std::string broken : {"<svg><text>a < b</text></svg>", "<svg><text>a & b</text></svg>", "<svg><g></svg>",
                                   "<svg a=\"1\" a=\"2\"/>", "<svg/><svg/>", "<svg x=1/>"})
    EXPECT_THROW(test::XmlReader::parse(broken), std::runtime_error) << broken;
}

TEST(ChartSvg, DrawsTheSameSeriesAndMarksAsThePng) {
  const ChartSpec chart = sample_chart();
  const ChartAxes axes = chart_axes(chart);
  const test::XmlElement root = test::XmlReader::parse(chart_svg(chart));
  const auto polylines = root.all("polyline");
  ASSERT_EQ(polylines.size(), chart.series.size());
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const auto expected = axes.series_points(chart.series[i]);
    const auto drawn = points_of(polylines[i]->attributes.at("points"));
    ASSERT_EQ(drawn.size(), expected.size()) << i;
    // Written with two decimals: within 0.005 px of the PNG's.
    for (std::size_t k = 0; k < drawn.size(); ++k) EXPECT_NEAR(cv::norm(drawn[k] - expected[k]), 0.0, 0.0072) << k;
  }
  EXPECT_TRUE(polylines[1]->attributes.count("stroke-dasharray"));
  EXPECT_FALSE(polylines[0]->attributes.count("stroke-dasharray"));
  // The mark: a dashed vertical line at its x, across the plot.
  const double x = axes.to_pixel(4.0, 0.0).x;
  int marks = 0;
  for (const auto* line : root.all("line"))
    if (line->attributes.count("stroke-dasharray") && std::abs(std::stod(line->attributes.at("x1")) - x) < 0.01 &&
        line->attributes.at("x1") == line->attributes.at("x2"))
      ++marks;
  EXPECT_EQ(marks, 1);
}

}  // namespace
}  // namespace cot::render
