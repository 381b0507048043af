#pragma once
// Line charts drawn with OpenCV: axes with ticks and labels, series (solid
// or dashed), a legend. Used for the --plots pictures and the video's inset.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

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
  void draw_legend(cv::Mat& image, const std::vector<ChartSeries>& series) const;

  cv::Point2d to_pixel(double x, double y) const;
  const cv::Rect& plot() const { return plot_; }
  double scale() const { return scale_; }

 private:
  double map_y(double y) const;
  cv::Rect area_, plot_;
  double x_low_, x_high_, y_low_, y_high_;
  bool log_y_;
  double scale_;
  std::string title_, x_label_, y_label_;
};

// Draws an anti-aliased polyline, dashed when `dash` > 0 (pixels).
void draw_polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& color, int thickness,
                   double dash);

// Text at `origin` (baseline left), anti-aliased.
void draw_text(cv::Mat& image, const std::string& text, cv::Point origin, double font_scale, const cv::Scalar& color,
               int thickness = 1);
cv::Size text_size(const std::string& text, double font_scale, int thickness = 1);
// `text` as it is when it is at most `max_width` pixels wide, else cut at a
// character boundary and ended with "..." to fit (a long scenario title
// would otherwise run off the frame).
std::string fit_text(const std::string& text, double font_scale, int thickness, int max_width);

}  // namespace cot::render
