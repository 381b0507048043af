#include "app/render/text.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace cot::render {
namespace {

const cv::Scalar kWhite(255, 255, 255), kInk(40, 40, 40);
const cv::Point kOrigin(20, 60);

cv::Mat drawn(const std::string& text, FontWeight weight = FontWeight::kRegular) {
  cv::Mat image(90, 240, CV_8UC3, kWhite);
  draw_text(image, text, kOrigin, 1.0, kInk, weight);
  return image;
}

// Pixels the text darkened at all.
int inked(const cv::Mat& image) {
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return cv::countNonZero(grey < 250);
}

bool same(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_L1) == 0.0; }

// The Hershey font drew each byte it had no glyph for as "?": a
// two-byte "°" came out as "??". Each of these must be a glyph of its own.
TEST(Text, CharactersBeyondAsciiDrawAsThemselvesNotQuestionMarks) {
  const cv::Mat question = drawn("?"), questions = drawn("??");
  const std::vector<std::string> characters = {"°", "·", "ρ", "×"};
  std::vector<cv::Mat> images;
  for (const std::string& c : characters) {
    const cv::Mat image = drawn(c);
    // A middle dot is the smallest of these: a few pixels at 30 px to the em.
    EXPECT_GE(inked(image), 6) << c;
    EXPECT_FALSE(same(image, question)) << c;
    EXPECT_FALSE(same(image, questions)) << c;
    for (std::size_t j = 0; j < images.size(); ++j) EXPECT_FALSE(same(image, images[j])) << c << " " << characters[j];
    images.push_back(image);
    // One character's advance, narrower than the two question marks the old font drew.
    EXPECT_LT(text_size(c, 1.0).width, text_size("??", 1.0).width) << c;
  }
}

TEST(Text, InkLiesWhereTextSizeSaysAndADigitIsAsTallAsTheOldFonts) {
  const std::string text = "kd·v/kp = 90°";
  const cv::Size size = text_size(text, 1.0);
  // Hershey's digit stood 22 px at scale 1; DejaVu's at 30 px to the em is 0.729 of it, within a pixel.
  EXPECT_NEAR(size.height, 22, 1);
  const cv::Mat image = drawn(text);
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  const cv::Rect ink = cv::boundingRect(grey < 250);
  // Within the advance (glyphs may overhang it by a pixel), and from the
  // digit's height above the baseline to the descenders below it.
  EXPECT_GE(ink.x, kOrigin.x - 1);
  EXPECT_LE(ink.x + ink.width, kOrigin.x + size.width + 1);
  EXPECT_GE(ink.y, kOrigin.y - size.height - 4);  // "k", "d" and "°" rise a little above the digits
  EXPECT_LE(ink.y + ink.height, kOrigin.y + 8);   // "p" descends
  EXPECT_GT(ink.width, size.width * 9 / 10);
}

TEST(Text, BoldIsHeavierAndAsWideOrWider) {
  const std::string text = "Box, four robots";
  EXPECT_GT(inked(drawn(text, FontWeight::kBold)), inked(drawn(text)));
  EXPECT_GE(text_size(text, 1.0, FontWeight::kBold).width, text_size(text, 1.0).width);
}

TEST(Text, SizeScalesWithTheFontScale) {
  EXPECT_NEAR(text_size("0000", 2.0).width, 2 * text_size("0000", 1.0).width, 2);
  EXPECT_DOUBLE_EQ(font_pixels(0.5), 15.0);
}

TEST(Text, MalformedUtf8DrawsAReplacementInsteadOfFailing) {
  const cv::Mat image = drawn(
      "a\xff"
      "b\xc3");
  EXPECT_GT(inked(image), inked(drawn("ab")));
}

TEST(Text, TextOffTheImageIsClippedAndAnotherImageTypeIsRefused) {
  cv::Mat image(10, 10, CV_8UC3, kWhite);
  EXPECT_NO_THROW(draw_text(image, "far off the edge", {-50, 5}, 1.0, kInk));
  EXPECT_NO_THROW(draw_text(image, "below", {0, 200}, 1.0, kInk));
  cv::Mat grey(10, 10, CV_8U, cv::Scalar(255));
  EXPECT_THROW(draw_text(grey, "x", {0, 8}, 1.0, kInk), std::invalid_argument);
}

TEST(Text, FittingKeepsTheEndAskedForAndCutsBeforeIt) {
  const std::string text = "Six Astrobee robots at random on the box with thrust limits: robot 5 grip force";
  const std::size_t end = std::string(": robot 5 grip force").size();
  const int width = text_size(text, 1.0).width / 2;
  const std::string fitted = fit_text(text, 1.0, FontWeight::kRegular, width, end);
  EXPECT_LE(text_size(fitted, 1.0).width, width);
  EXPECT_EQ(fitted.substr(fitted.size() - end - 3), "...: robot 5 grip force") << fitted;
  EXPECT_EQ(fitted.substr(0, 10), "Six Astrob");
  // Where even the end and "..." do not fit, the end is cut as any text is.
  const int narrow = text_size("...: robot 5", 1.0).width;
  const std::string cut = fit_text(text, 1.0, FontWeight::kRegular, narrow, end);
  EXPECT_LE(text_size(cut, 1.0).width, narrow);
  EXPECT_EQ(cut.substr(cut.size() - 3), "...");
  EXPECT_EQ(cut.substr(0, 3), "Six");
}

}  // namespace
}  // namespace cot::render
