#include "app/render/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

namespace cot::render {
namespace {

// Fixed-point pixel coordinates for OpenCV's drawing: 4 fractional bits, so
// lines land between pixels as precisely as anti-aliasing can show.
constexpr int kShift = 4;

cv::Point fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))), static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGridLine(225, 225, 225);

}  // namespace

std::vector<double> nice_ticks(double low, double high, int target) {
  if (!(high > low)) return {low};
  const double raw = (high - low) / std::max(1, target);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (const double f : {1.0, 2.0, 5.0, 10.0})
    if (f * decade >= raw) {
      step = f * decade;
      break;
    }
  std::vector<double> ticks;
  const long first = static_cast<long>(std::ceil(low / step - 1e-9));
  const long last = static_cast<long>(std::floor(high / step + 1e-9));
  for (long i = first; i <= last; ++i) ticks.push_back(static_cast<double>(i) * step);
  return ticks;
}

std::string tick_label(double value, double step) {
  char text[32];
  if (std::abs(value) < 1e-12 * std::max(1.0, step)) return "0";
  if (step < 1e-3 || std::abs(value) >= 1e5) {
    std::snprintf(text, sizeof text, "%.0e", value);
    return text;
  }
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void draw_polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& color, int thickness,
                   double dash) {
  if (points.size() < 2) return;
  if (dash <= 0.0) {
    std::vector<cv::Point> fixed_points;
    fixed_points.reserve(points.size());
    for (const auto& p : points) fixed_points.push_back(fixed(p));
    cv::polylines(image, fixed_points, false, color, thickness, cv::LINE_AA, kShift);
    return;
  }
  // Walk the line, drawing the "on" half of each dash period.
  double phase = 0.0;  // distance into the current period
  for (std::size_t i = 1; i < points.size(); ++i) {
    const cv::Point2d a = points[i - 1], d = points[i] - points[i - 1];
    const double length = std::hypot(d.x, d.y);
    double done = 0.0;
    while (done < length) {
      const bool on = phase < dash;
      const double step = std::min(length - done, (on ? dash : 2.0 * dash) - phase);
      if (on)
        cv::line(image, fixed(a + d * (done / length)), fixed(a + d * ((done + step) / length)), color, thickness,
                 cv::LINE_AA, kShift);
      done += step;
      phase = std::fmod(phase + step, 2.0 * dash);
    }
  }
}

int scaled_thickness(double thickness, double scale) {
  return std::max(1, static_cast<int>(std::lround(thickness * scale)));
}

ChartAxes::ChartAxes(cv::Rect area, double x_low, double x_high, double y_low, double y_high, bool log_y, double scale,
                     std::string title, std::string x_label, std::string y_label)
    : area_(area),
      x_low_(x_low),
      x_high_(x_high),
      y_low_(y_low),
      y_high_(y_high),
      log_y_(log_y),
      scale_(scale),
      title_(std::move(title)),
      x_label_(std::move(x_label)),
      y_label_(std::move(y_label)) {
  const double font = label_font();
  const int line = text_size("0", font).height;
  const int left = static_cast<int>(text_size("-0.000", font).width + (y_label_.empty() ? 0 : 2.2 * line) + 10 * scale);
  const int top = static_cast<int>((title_.empty() ? 0.8 : 2.6) * line + 6 * scale);
  // Below the plot: a gap, the tick labels, and when there is one a gap and the axis label.
  const double gap = 6 * scale;
  const int bottom = static_cast<int>(x_label_.empty() ? 2 * gap + line : 3 * gap + 2.4 * line);
  const int right = static_cast<int>(text_size("0000", font).width / 2 + 8 * scale);  // room for the last tick label
  plot_ = cv::Rect(area.x + left, area.y + top, std::max(10, area.width - left - right),
                   std::max(10, area.height - top - bottom));
}

double ChartAxes::map_y(double y) const {
  if (log_y_)
    return (std::log10(std::max(y, 1e-300)) - std::log10(y_low_)) / (std::log10(y_high_) - std::log10(y_low_));
  return (y - y_low_) / (y_high_ - y_low_);
}

cv::Point2d ChartAxes::to_pixel(double x, double y) const {
  const double u = (x - x_low_) / (x_high_ - x_low_);
  const double v = map_y(y);
  return {plot_.x + u * plot_.width, plot_.y + (1.0 - v) * plot_.height};
}

int ChartAxes::thin_line() const { return scaled_thickness(1.0, scale_); }

std::vector<ChartTick> ChartAxes::x_ticks() const {
  const auto ticks = nice_ticks(x_low_, x_high_, 6);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  std::vector<ChartTick> out;
  for (const double x : ticks) {
    const double pixel = to_pixel(x, y_low_).x;
    const std::string label = tick_label(x, step);
    const cv::Size size = text_size(label, label_font());
    out.push_back({pixel,
                   {label,
                    {static_cast<int>(pixel) - size.width / 2,
                     plot_.y + plot_.height + static_cast<int>(6 * scale_) + size.height},
                    label_font(),
                    FontWeight::kRegular,
                    kInk,
                    TextAnchor::kMiddle}});
  }
  return out;
}

std::vector<ChartTick> ChartAxes::y_ticks() const {
  std::vector<std::pair<double, std::string>> ticks;
  if (log_y_) {
    for (long e = std::lround(std::ceil(std::log10(y_low_) - 1e-9));
         e <= std::lround(std::floor(std::log10(y_high_) + 1e-9)); ++e) {
      const double value = std::pow(10.0, static_cast<double>(e));
      ticks.emplace_back(value, e >= 0 && e < 4 ? tick_label(value, 1.0) : tick_label(value, value));
    }
  } else {
    const auto values = nice_ticks(y_low_, y_high_, 5);
    const double step = values.size() > 1 ? values[1] - values[0] : 1.0;
    for (const double y : values) ticks.emplace_back(y, tick_label(y, step));
  }
  std::vector<ChartTick> out;
  for (const auto& [value, label] : ticks) {
    const double pixel = to_pixel(x_low_, value).y;
    const cv::Size size = text_size(label, label_font());
    out.push_back({pixel,
                   {label,
                    {plot_.x - size.width - 6, static_cast<int>(pixel) + size.height / 2},
                    label_font(),
                    FontWeight::kRegular,
                    kInk,
                    TextAnchor::kEnd}});
  }
  return out;
}

ChartText ChartAxes::title() const {
  if (title_.empty()) return {};
  const double font = 1.2 * label_font();
  const int margin = static_cast<int>(8 * scale_);
  // What the chart shows comes after the run's name ("Box, four robots:
  // robot 5 grip force"): a long name is cut, not that.
  const std::size_t colon = title_.rfind(": ");
  const std::size_t kept_end = colon == std::string::npos ? 0 : title_.size() - colon;
  const std::string text = fit_text(title_, font, FontWeight::kBold, area_.width - 2 * margin, kept_end);
  const int width = text_size(text, font, FontWeight::kBold).width;
  const int centred = plot_.x + (plot_.width - width) / 2;
  const int x = std::clamp(centred, area_.x + margin, area_.x + area_.width - margin - width);
  return {text, {x, plot_.y - text_size("0", label_font()).height}, font, FontWeight::kBold, kInk, TextAnchor::kMiddle};
}

ChartText ChartAxes::x_label() const {
  if (x_label_.empty()) return {};
  const double font = label_font();
  const cv::Size size = text_size(x_label_, font);
  const int line = text_size("0", font).height;
  return {
      x_label_,
      {plot_.x + (plot_.width - size.width) / 2, plot_.y + plot_.height + static_cast<int>(12 * scale_ + 2.2 * line)},
      font,
      FontWeight::kRegular,
      kInk,
      TextAnchor::kMiddle};
}

cv::Point2d ChartAxes::y_label_centre() const {
  const int height = text_size(y_label_, label_font()).height;
  return {area_.x + 4 * scale_ + height, plot_.y + plot_.height / 2.0};
}

std::vector<cv::Point2d> ChartAxes::series_points(const ChartSeries& series, long count) const {
  const std::size_t n = count < 0 ? series.x.size() : std::min(series.x.size(), static_cast<std::size_t>(count));
  std::vector<cv::Point2d> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    cv::Point2d p = to_pixel(series.x[i], series.y[i]);
    p.x = std::clamp(p.x, double(plot_.x), double(plot_.x + plot_.width));
    p.y = std::clamp(p.y, double(plot_.y), double(plot_.y + plot_.height));
    // Skip points that add nothing at this resolution (long runs have
    // thousands of frames for a few hundred pixels).
    if (!points.empty() && i + 1 < n && std::abs(p.x - points.back().x) < 0.5 && std::abs(p.y - points.back().y) < 0.5)
      continue;
    points.push_back(p);
  }
  return points;
}

bool ChartAxes::shows(const ChartMark& mark) const {
  const double x = to_pixel(mark.x, y_low_).x;
  return x >= plot_.x && x <= plot_.x + plot_.width;
}

std::vector<ChartText> ChartAxes::mark_labels(const std::vector<ChartMark>& marks) const {
  const double font = 0.42 * scale_;
  const int row = static_cast<int>(1.9 * text_size("0", font).height);
  std::vector<ChartText> labels;
  int rows = 0;
  for (const auto& mark : marks) {
    if (mark.label.empty() || !shows(mark)) continue;
    const int x = static_cast<int>(to_pixel(mark.x, y_low_).x);
    const int width = text_size(mark.label, font).width;
    const int left = x + 6 > plot_.x + plot_.width - width ? x - width - 6 : x + 6;
    const bool right = left > x;
    labels.push_back({mark.label,
                      {left, plot_.y + plot_.height - 10 - rows++ * row},
                      font,
                      FontWeight::kRegular,
                      mark.color,
                      right ? TextAnchor::kStart : TextAnchor::kEnd});
  }
  return labels;
}

LegendLayout ChartAxes::legend(const std::vector<ChartSeries>& series) const {
  LegendLayout layout;
  const double font = 0.45 * scale_;
  const int line = static_cast<int>(text_size("0", font).height * 1.9);
  const int swatch = static_cast<int>(26 * scale_);
  int width = 0, rows = 0;
  for (const auto& s : series)
    if (!s.label.empty()) {
      width = std::max(width, text_size(s.label, font).width);
      ++rows;
    }
  if (rows == 0) return layout;
  const int pad = static_cast<int>(8 * scale_);
  layout.box = cv::Rect(plot_.x + plot_.width - width - swatch - 3 * pad, plot_.y + pad,
                        width + swatch + 2 * pad + pad / 2, rows * line + pad);
  int y = layout.box.y + pad / 2 + line / 2;
  for (const auto& s : series) {
    if (s.label.empty()) continue;
    layout.rows.push_back({&s,
                           {double(layout.box.x + pad), double(y)},
                           {double(layout.box.x + pad + swatch), double(y)},
                           {s.label, {layout.box.x + 2 * pad + swatch, y + text_size("0", font).height / 2}, font}});
    y += line;
  }
  return layout;
}

void ChartAxes::draw_frame(cv::Mat& image) const {
  const int thin = thin_line();
  cv::rectangle(image, plot_, cv::Scalar(255, 255, 255), cv::FILLED);
  const double font = label_font();
  for (const auto& tick : x_ticks())
    cv::line(image, fixed({tick.pixel, double(plot_.y)}), fixed({tick.pixel, double(plot_.y + plot_.height)}),
             kGridLine, thin, cv::LINE_AA, kShift);
  for (const auto& tick : y_ticks())
    cv::line(image, fixed({double(plot_.x), tick.pixel}), fixed({double(plot_.x + plot_.width), tick.pixel}), kGridLine,
             thin, cv::LINE_AA, kShift);
  cv::rectangle(image, plot_, kInk, thin, cv::LINE_AA);
  std::vector<ChartText> texts = {title(), x_label()};
  for (const auto& tick : x_ticks()) texts.push_back(tick.label);
  for (const auto& tick : y_ticks()) texts.push_back(tick.label);
  for (const ChartText& text : texts)
    if (!text.text.empty()) draw_text(image, text.text, text.origin, text.font, text.color, text.weight);
  if (!y_label_.empty()) {
    // OpenCV writes only horizontally: draw the label into a strip and turn it.
    const cv::Size size = text_size(y_label_, font);
    const cv::Vec3b background = image.at<cv::Vec3b>(area_.y, area_.x);
    cv::Mat strip(size.height * 2, size.width + 4, CV_8UC3, cv::Scalar(background[0], background[1], background[2]));
    draw_text(strip, y_label_, {2, size.height + size.height / 2}, font, kInk);
    cv::Mat turned;
    cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x = area_.x + static_cast<int>(4 * scale_);
    const int y = plot_.y + (plot_.height - turned.rows) / 2;
    const cv::Rect target(x, std::max(area_.y, y), turned.cols,
                          std::min(turned.rows, image.rows - std::max(area_.y, y)));
    turned(cv::Rect(0, 0, target.width, target.height)).copyTo(image(target));
  }
}

void ChartAxes::draw_series(cv::Mat& image, const ChartSeries& series, long count) const {
  draw_polyline(image, series_points(series, count), series.color, scaled_thickness(series.thickness, scale_),
                series.dash * scale_);
}

void ChartAxes::draw_mark(cv::Mat& image, const ChartMark& mark) const {
  if (!shows(mark)) return;
  const double x = to_pixel(mark.x, y_low_).x;
  draw_polyline(image, {{x, double(plot_.y)}, {x, double(plot_.y + plot_.height)}}, mark.color,
                scaled_thickness(1.0, scale_), 5.0 * scale_);
}

void ChartAxes::draw_legend(cv::Mat& image, const std::vector<ChartSeries>& series) const {
  const LegendLayout layout = legend(series);
  if (layout.rows.empty()) return;
  cv::rectangle(image, layout.box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(image, layout.box, cv::Scalar(180, 180, 180), 1, cv::LINE_AA);
  for (const auto& row : layout.rows) {
    draw_polyline(image, {row.swatch_from, row.swatch_to}, row.series->color,
                  scaled_thickness(row.series->thickness, scale_), row.series->dash * scale_ * 0.5);
    draw_text(image, row.text.text, row.text.origin, row.text.font, row.text.color, row.text.weight);
  }
}

ChartAxes chart_axes(const ChartSpec& chart) {
  return ChartAxes(cv::Rect(0, 0, chart.size.width, chart.size.height), chart.x_low, chart.x_high, chart.y_low,
                   chart.y_high, chart.log_y, chart.scale, chart.title, chart.x_label, chart.y_label);
}

cv::Mat draw_chart(const ChartSpec& chart) {
  cv::Mat image(chart.size, CV_8UC3, cv::Scalar(255, 255, 255));
  const ChartAxes axes = chart_axes(chart);
  axes.draw_frame(image);
  for (const auto& mark : chart.marks) axes.draw_mark(image, mark);
  for (const auto& label : axes.mark_labels(chart.marks))
    draw_text(image, label.text, label.origin, label.font, label.color, label.weight);
  for (const auto& s : chart.series) axes.draw_series(image, s);
  axes.draw_legend(image, chart.series);
  return image;
}

}  // namespace cot::render
