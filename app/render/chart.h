#pragma once
// Line charts: axes with ticks and labels, series (solid or dashed),
// vertical marks, a legend. A chart is described once (ChartSpec) and drawn
// by either back end: OpenCV into an image (draw_chart, the --plots PNGs)
// or SVG text (chart_svg.h, for papers). Both take every position from one
// layout (ChartAxes), so the two pictures agree. The video's inset draws
// with ChartAxes directly, a prefix of its curve per frame.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "app/render/text.h"

namespace cot::render {

// Tick positions for [low, high]: about `target` steps of 1, 2 or 5 × 10^k.
std::vector<double> nice_ticks(double low, double high, int target);

// Short label for a tick value: "0", "0.5", "-2", "1e-03".
std::string tick_label(double value, double step);

struct ChartSeries {
  std::vector<double> x, y;
  cv::Scalar color;        // BGR
  double thickness = 2.0;  // px before scaling
  double dash = 0.0;       // dash length in px before scaling; 0 for solid
  std::string label;       // legend text; empty for none
};

// A dashed vertical line across the plot at `x` (a settling time, a fault),
// its label beside it at the foot of the plot.
struct ChartMark {
  double x = 0.0;
  cv::Scalar color;
  std::string label;
};

// Everything a chart shows, for either back end.
struct ChartSpec {
  cv::Size size{1500, 900};  // pixels
  double scale = 2.0;        // fonts and line widths
  std::string title, x_label, y_label;
  double x_low = 0.0, x_high = 1.0, y_low = 0.0, y_high = 1.0;
  bool log_y = false;               // needs y_low > 0
  std::vector<ChartSeries> series;  // drawn in order; those with a label are in the legend
  std::vector<ChartMark> marks;     // drawn under the series
};

// A text to draw: its baseline-left origin, font scale and weight (text.h;
// the SVG back end sizes its font to match, and keeps the text's `anchor`
// where the raster draws it, since the viewer's font may be another).
enum class TextAnchor { kStart, kMiddle, kEnd };

struct ChartText {
  std::string text;
  cv::Point origin;
  double font = 1.0;
  FontWeight weight = FontWeight::kRegular;
  cv::Scalar color{40, 40, 40};  // BGR; the charts' ink unless a mark's
  TextAnchor anchor = TextAnchor::kStart;
};

struct ChartTick {
  double pixel;  // x of an x tick, y of a y tick
  ChartText label;
};

struct LegendLayout {
  cv::Rect box;  // empty when no series has a label
  struct Row {
    const ChartSeries* series;
    cv::Point2d swatch_from, swatch_to;
    ChartText text;
  };
  std::vector<Row> rows;
};

class ChartAxes {
 public:
  // Lays the axes out inside `area` of an image: room for the title, tick
  // labels and axis labels, then the plot rectangle. `scale` multiplies
  // fonts and line widths. A logarithmic y axis needs y_low > 0.
  ChartAxes(cv::Rect area, double x_low, double x_high, double y_low, double y_high, bool log_y, double scale,
            std::string title, std::string x_label, std::string y_label);

  // Background, grid, ticks, tick labels, axis labels and title.
  void draw_frame(cv::Mat& image) const;
  // Points outside the axes are clipped to the plot rectangle. `count`
  // limits the series to its first points (-1: all).
  void draw_series(cv::Mat& image, const ChartSeries& series, long count = -1) const;
  void draw_mark(cv::Mat& image, const ChartMark& mark) const;
  void draw_legend(cv::Mat& image, const std::vector<ChartSeries>& series) const;

  cv::Point2d to_pixel(double x, double y) const;
  const cv::Rect& area() const { return area_; }
  const cv::Rect& plot() const { return plot_; }
  double scale() const { return scale_; }

  // The layout both back ends draw from.
  std::vector<ChartTick> x_ticks() const;
  std::vector<ChartTick> y_ticks() const;
  // The title, shortened with "..." to fit the area (the run's name cut,
  // what follows its last ": " kept), centred over the plot where it fits
  // there, else kept inside the area; empty text when untitled.
  ChartText title() const;
  ChartText x_label() const;
  // The y label, drawn turned a quarter left, centred on y_label_centre().
  const std::string& y_label() const { return y_label_; }
  cv::Point2d y_label_centre() const;
  double label_font() const { return 0.5 * scale_; }
  int thin_line() const;
  // The series' pixels, clipped to the plot and thinned to what shows.
  std::vector<cv::Point2d> series_points(const ChartSeries& series, long count = -1) const;
  // Whether a mark's x is inside the plot, where its line goes from
  // (x, top) to (x, bottom).
  bool shows(const ChartMark& mark) const;
  // The marks' labels at the foot of the plot, one row up per mark, beside
  // the line (to its left where the right runs out); empty for unlabelled
  // marks and those outside.
  std::vector<ChartText> mark_labels(const std::vector<ChartMark>& marks) const;
  LegendLayout legend(const std::vector<ChartSeries>& series) const;

 private:
  double map_y(double y) const;
  cv::Rect area_, plot_;
  double x_low_, x_high_, y_low_, y_high_;
  bool log_y_;
  double scale_;
  std::string title_, x_label_, y_label_;
};

// The axes of a whole chart, filling its image.
ChartAxes chart_axes(const ChartSpec& chart);

// The raster back end: the chart as a BGR image.
cv::Mat draw_chart(const ChartSpec& chart);

// Draws an anti-aliased polyline, dashed when `dash` > 0 (pixels).
void draw_polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& color, int thickness,
                   double dash);

// Line widths in pixels for a width `thickness` before scaling.
int scaled_thickness(double thickness, double scale);

}  // namespace cot::render
