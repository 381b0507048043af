#include "app/render/chart_svg.h"

#include <cstdio>
#include <sstream>

namespace cot::render {
namespace {

std::string colour(const cv::Scalar& bgr) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", static_cast<int>(bgr[2]), static_cast<int>(bgr[1]),
                static_cast<int>(bgr[0]));
  return text;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  std::string out = text;
  while (out.back() == '0') out.pop_back();
  if (out.back() == '.') out.pop_back();
  return out == "-0" ? "0" : out;
}

std::string dash_attribute(double dash) {
  return dash > 0.0 ? " stroke-dasharray=\"" + number(dash) + " " + number(dash) + "\"" : "";
}

void line(std::ostringstream& out, cv::Point2d a, cv::Point2d b, const cv::Scalar& stroke, int width, double dash) {
  out << "<line x1=\"" << number(a.x) << "\" y1=\"" << number(a.y) << "\" x2=\"" << number(b.x) << "\" y2=\""
      << number(b.y) << "\" stroke=\"" << colour(stroke) << "\" stroke-width=\"" << width << "\""
      << dash_attribute(dash) << "/>\n";
}

void text(std::ostringstream& out, const ChartText& t) {
  if (t.text.empty()) return;
  const cv::Size size = text_size(t.text, t.font, t.weight);
  const double size_px = font_pixels(t.font);
  const double x = t.origin.x + (t.anchor == TextAnchor::kStart    ? 0.0
                                 : t.anchor == TextAnchor::kMiddle ? size.width / 2.0
                                                                   : static_cast<double>(size.width));
  const char* anchor = t.anchor == TextAnchor::kStart ? "start" : t.anchor == TextAnchor::kMiddle ? "middle" : "end";
  out << "<text x=\"" << number(x) << "\" y=\"" << t.origin.y << "\" font-size=\"" << number(size_px)
      << "\" text-anchor=\"" << anchor << "\" fill=\"" << colour(t.color) << "\""
      << (t.weight == FontWeight::kBold ? " font-weight=\"bold\"" : "") << ">" << xml_escaped(t.text) << "</text>\n";
}

void polyline(std::ostringstream& out, const std::vector<cv::Point2d>& points, const cv::Scalar& stroke, int width,
              double dash) {
  if (points.size() < 2) return;
  out << "<polyline fill=\"none\" stroke=\"" << colour(stroke) << "\" stroke-width=\"" << width
      << "\" stroke-linejoin=\"round\"" << dash_attribute(dash) << " points=\"";
  for (std::size_t i = 0; i < points.size(); ++i)
    out << (i ? " " : "") << number(points[i].x) << "," << number(points[i].y);
  out << "\"/>\n";
}

void rect(std::ostringstream& out, const cv::Rect& r, const std::string& attributes) {
  out << "<rect x=\"" << r.x << "\" y=\"" << r.y << "\" width=\"" << r.width << "\" height=\"" << r.height << "\" "
      << attributes << "/>\n";
}

}  // namespace

std::string xml_escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 has no place for the other control characters.
        out += static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' ? ' ' : c;
    }
  }
  return out;
}

std::string chart_svg(const ChartSpec& chart) {
  const ChartAxes axes = chart_axes(chart);
  const cv::Rect& plot = axes.plot();
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  const int thin = axes.thin_line();
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << chart.size.width << "\" height=\"" << chart.size.height
      << "\" viewBox=\"0 0 " << chart.size.width << " " << chart.size.height
      << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n"
      << "<title>" << xml_escaped(chart.title) << "</title>\n";
  rect(out, {0, 0, chart.size.width, chart.size.height}, "fill=\"#ffffff\"");
  for (const auto& tick : axes.x_ticks())
    line(out, {tick.pixel, double(plot.y)}, {tick.pixel, double(plot.y + plot.height)}, grid, thin, 0.0);
  for (const auto& tick : axes.y_ticks())
    line(out, {double(plot.x), tick.pixel}, {double(plot.x + plot.width), tick.pixel}, grid, thin, 0.0);
  rect(out, plot, "fill=\"none\" stroke=\"" + colour(ink) + "\" stroke-width=\"" + std::to_string(thin) + "\"");
  text(out, axes.title());
  text(out, axes.x_label());
  for (const auto& tick : axes.x_ticks()) text(out, tick.label);
  for (const auto& tick : axes.y_ticks()) text(out, tick.label);
  if (!axes.y_label().empty()) {
    const cv::Point2d c = axes.y_label_centre();
    const double size_px = font_pixels(axes.label_font());
    out << "<text transform=\"rotate(-90 " << number(c.x) << " " << number(c.y) << ")\" x=\"" << number(c.x)
        << "\" y=\"" << number(c.y) << "\" font-size=\"" << number(size_px) << "\" text-anchor=\"middle\" fill=\""
        << colour(ink) << "\">" << xml_escaped(axes.y_label()) << "</text>\n";
  }
  for (const auto& mark : chart.marks)
    if (axes.shows(mark)) {
      const double x = axes.to_pixel(mark.x, chart.y_low).x;
      line(out, {x, double(plot.y)}, {x, double(plot.y + plot.height)}, mark.color, thin, 5.0 * chart.scale);
    }
  for (const auto& label : axes.mark_labels(chart.marks)) text(out, label);
  // The series clipped to the plot, as the PNG's are.
  for (const auto& s : chart.series)
    polyline(out, axes.series_points(s), s.color, scaled_thickness(s.thickness, chart.scale), s.dash * chart.scale);
  const LegendLayout legend = axes.legend(chart.series);
  if (!legend.rows.empty()) {
    rect(out, legend.box, "fill=\"#ffffff\" stroke=\"#b4b4b4\" stroke-width=\"1\"");
    for (const auto& row : legend.rows) {
      line(out, row.swatch_from, row.swatch_to, row.series->color, scaled_thickness(row.series->thickness, chart.scale),
           row.series->dash * chart.scale * 0.5);
      text(out, row.text);
    }
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace cot::render
