#include "app/render/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace cot::render {
namespace {

// DejaVu Sans's digits stand 0.729 em tall: an em of 30 pixels per font
// scale gives the Hershey font's 22-pixel digit at scale 1.
constexpr double kPixelsPerScale = 30.0;

struct Glyph {
  cv::Mat coverage;  // CV_8U, 0 (none) to 255 (full ink)
  int left = 0;      // from the pen to the bitmap's left edge
  int top = 0;       // from the baseline up to the bitmap's top row
  int advance = 0;   // pixels the pen moves on
};

// The two faces and every glyph drawn so far. One for the process, behind a
// lock: the video draws its overlay on its own thread.
class Fonts {
 public:
  Fonts() {
    if (FT_Init_FreeType(&library_) != 0) throw std::runtime_error("FreeType: cannot initialise");
    faces_[0] = open(COTRANSPORT_FONT_DIR "/DejaVuSans.ttf");
    faces_[1] = open(COTRANSPORT_FONT_DIR "/DejaVuSans-Bold.ttf");
  }
  ~Fonts() { FT_Done_FreeType(library_); }  // closes the faces too
  Fonts(const Fonts&) = delete;
  Fonts& operator=(const Fonts&) = delete;

  const Glyph& glyph(FontWeight weight, int pixels, char32_t code) {
    const auto key = std::make_tuple(weight, pixels, code);
    const auto found = glyphs_.find(key);
    if (found != glyphs_.end()) return found->second;
    FT_Face face = faces_[weight == FontWeight::kBold ? 1 : 0];
    if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixels)) != 0 || FT_Load_Char(face, code, FT_LOAD_RENDER) != 0)
      throw std::runtime_error("FreeType: cannot render character U+" + std::to_string(code) + " at " +
                               std::to_string(pixels) + " px");
    const FT_GlyphSlot slot = face->glyph;
    Glyph glyph;
    glyph.coverage = cv::Mat(static_cast<int>(slot->bitmap.rows), static_cast<int>(slot->bitmap.width), CV_8U);
    for (int row = 0; row < glyph.coverage.rows; ++row)
      for (int col = 0; col < glyph.coverage.cols; ++col)
        glyph.coverage.at<std::uint8_t>(row, col) = slot->bitmap.buffer[row * slot->bitmap.pitch + col];
    glyph.left = slot->bitmap_left;
    glyph.top = slot->bitmap_top;
    glyph.advance = static_cast<int>((slot->advance.x + 32) >> 6);
    return glyphs_.emplace(key, std::move(glyph)).first->second;
  }

  std::mutex& lock() { return lock_; }

 private:
  FT_Face open(const char* path) {
    FT_Face face = nullptr;
    if (FT_New_Face(library_, path, 0, &face) != 0)
      throw std::runtime_error(std::string("cannot read the font ") + path +
                               " (Debian's fonts-dejavu-core has it: scripts/install-dependencies.sh)");
    return face;
  }

  FT_Library library_ = nullptr;
  FT_Face faces_[2] = {nullptr, nullptr};
  std::map<std::tuple<FontWeight, int, char32_t>, Glyph> glyphs_;
  std::mutex lock_;
};

Fonts& fonts() {
  static Fonts instance;
  return instance;
}

int pixels_of(double font_scale) { return std::max(1, static_cast<int>(std::lround(font_pixels(font_scale)))); }

// The characters of UTF-8 text; a malformed sequence reads as U+FFFD.
std::vector<char32_t> characters(const std::string& text) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const int length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
    char32_t code = length == 1 ? lead : length == 2 ? lead & 0x1F : length == 3 ? lead & 0x0F : lead & 0x07;
    bool valid = length > 0 && i + static_cast<std::size_t>(length) <= text.size();
    for (int k = 1; valid && k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      valid = (next & 0xC0) == 0x80;
      code = (code << 6) | (next & 0x3F);
    }
    out.push_back(valid ? code : U'\uFFFD');
    i += valid ? static_cast<std::size_t>(length) : 1;
  }
  return out;
}

void blend(cv::Mat& image, const Glyph& glyph, cv::Point at, const cv::Scalar& color) {
  const cv::Rect placed(at.x, at.y, glyph.coverage.cols, glyph.coverage.rows);
  const cv::Rect shown = placed & cv::Rect(0, 0, image.cols, image.rows);
  for (int y = shown.y; y < shown.y + shown.height; ++y) {
    const std::uint8_t* ink = glyph.coverage.ptr<std::uint8_t>(y - at.y) + (shown.x - at.x);
    cv::Vec3b* pixel = image.ptr<cv::Vec3b>(y) + shown.x;
    for (int x = 0; x < shown.width; ++x, ++ink, ++pixel) {
      const int a = *ink;
      if (a == 0) continue;
      for (int c = 0; c < 3; ++c)
        (*pixel)[c] = static_cast<std::uint8_t>(((*pixel)[c] * (255 - a) + static_cast<int>(color[c]) * a + 127) / 255);
    }
  }
}

}  // namespace

double font_pixels(double font_scale) { return kPixelsPerScale * font_scale; }

void draw_text(cv::Mat& image, const std::string& text, cv::Point origin, double font_scale, const cv::Scalar& color,
               FontWeight weight) {
  if (image.type() != CV_8UC3) throw std::invalid_argument("draw_text: the image must be 8-bit BGR");
  const int pixels = pixels_of(font_scale);
  Fonts& all = fonts();
  const std::lock_guard<std::mutex> hold(all.lock());
  int pen = origin.x;
  for (const char32_t code : characters(text)) {
    const Glyph& glyph = all.glyph(weight, pixels, code);
    blend(image, glyph, {pen + glyph.left, origin.y - glyph.top}, color);
    pen += glyph.advance;
  }
}

cv::Size text_size(const std::string& text, double font_scale, FontWeight weight) {
  const int pixels = pixels_of(font_scale);
  Fonts& all = fonts();
  const std::lock_guard<std::mutex> hold(all.lock());
  int width = 0;
  for (const char32_t code : characters(text)) width += all.glyph(weight, pixels, code).advance;
  return {width, all.glyph(weight, pixels, U'0').top};
}

std::string fit_text(const std::string& text, double font_scale, FontWeight weight, int max_width,
                     std::size_t kept_end) {
  if (text_size(text, font_scale, weight).width <= max_width) return text;
  const std::string end = kept_end < text.size() ? text.substr(text.size() - kept_end) : std::string();
  const bool keeps_end = !end.empty() && text_size("..." + end, font_scale, weight).width <= max_width;
  const std::string tail = "..." + (keeps_end ? end : std::string());
  const std::size_t cut_within = text.size() - (keeps_end ? end.size() : 0);
  // Where the text may be cut: never inside a UTF-8 sequence.
  std::vector<std::size_t> cuts;
  for (std::size_t i = 0; i < cut_within; ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) cuts.push_back(i);
  const auto fits = [&](std::size_t length) {
    return text_size(text.substr(0, length) + tail, font_scale, weight).width <= max_width;
  };
  // A longer start is never narrower, so the longest that fits is found by
  // bisection: a few measures however long the text, not one per byte.
  std::size_t low = 0, high = cuts.size();  // cuts[0..low) fit; cuts[high..) do not
  while (low < high) {
    const std::size_t middle = (low + high) / 2;
    if (fits(cuts[middle]))
      low = middle + 1;
    else
      high = middle;
  }
  // Cut after a word, not after the space or comma that ended it.
  std::string head = low == 0 ? std::string() : text.substr(0, cuts[low - 1]);
  while (!head.empty() && std::string(" ,;:").find(head.back()) != std::string::npos) head.pop_back();
  return head + tail;
}

}  // namespace cot::render
