#pragma once
// Text on the raster pictures (video overlay, snapshot, PNG plots): UTF-8
// drawn with DejaVu Sans through FreeType, so that "90°", "kd·v/kp", "ρ_o"
// and "×" show as the SVG plots show them (OpenCV's own Hershey font has
// ASCII only and draws "??" for anything else). Each glyph is rendered once
// per size and weight and kept; drawing blends its coverage onto the image.
//
// Sizes are font scales as OpenCV's putText takes them: at scale 1 a digit
// stands about 22 pixels tall, as the Hershey font's does, so the layouts
// sized for that font keep their proportions.

#include <opencv2/core.hpp>
#include <string>

namespace cot::render {

enum class FontWeight { kRegular, kBold };

// The font's size in pixels (its em) at `font_scale`; what an SVG font-size
// should be for the same text.
double font_pixels(double font_scale);

// Text at `origin` (baseline left) on a BGR image (CV_8UC3), anti-aliased.
// A character the font lacks draws as its empty box.
// @throws std::runtime_error when the font cannot be read (exit 3: the
// machine lacks fonts-dejavu-core), std::invalid_argument for another image type.
void draw_text(cv::Mat& image, const std::string& text, cv::Point origin, double font_scale, const cv::Scalar& color,
               FontWeight weight = FontWeight::kRegular);

// The width the text advances and the height of a digit above the baseline
// (the same for every text at a scale, so that lines of text align).
cv::Size text_size(const std::string& text, double font_scale, FontWeight weight = FontWeight::kRegular);

// `text` as it is when it is at most `max_width` pixels wide, else cut at a
// character boundary and "..." put in to fit (a long scenario title would
// otherwise run off the frame), with the spaces and ",;:" before the cut
// left out. The cut is at the end, or just before the
// last `kept_end` bytes where those fit with "..." (a chart's title keeps
// what the chart shows, after the run's name); `kept_end` must fall on a
// character boundary.
std::string fit_text(const std::string& text, double font_scale, FontWeight weight, int max_width,
                     std::size_t kept_end = 0);

}  // namespace cot::render
