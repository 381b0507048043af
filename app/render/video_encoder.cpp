#include "app/render/video_encoder.h"

#include <stdexcept>
#include <system_error>
#include <vector>

#include "app/common/atomic_file.h"
#include "app/render/stream_remux.h"

namespace cot::render {
namespace {

struct Choice {
  const char* extension;
  const char* fourcc;
  const char* name;
  const char* codec_id;
};

const Choice kH264{".mp4", "avc1", "H.264 in MP4", "h264"};
const Choice kVp9{".webm", "VP90", "VP9 in WebM", "vp9"};

// The writer's own file, distinct from the one write_atomically uses for
// the remuxed result.
std::filesystem::path encoding_path_for(const std::filesystem::path& target) {
  return create_temporary_for(target.parent_path() /
                              (target.stem().string() + ".encoding" + target.extension().string()));
}

void remove_quietly(const std::filesystem::path& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

}  // namespace

VideoEncoder::VideoEncoder(const std::filesystem::path& stem, cv::Size size, int fps, VideoCodec codec) : size_(size) {
  if (size.width <= 0 || size.height <= 0 || size.width % 2 != 0 || size.height % 2 != 0)
    throw std::invalid_argument("video size must be positive and even (yuv420p), got " + std::to_string(size.width) +
                                "x" + std::to_string(size.height));
  std::vector<Choice> choices;
  if (codec != VideoCodec::kVp9) choices.push_back(kH264);
  if (codec != VideoCodec::kH264) choices.push_back(kVp9);
  std::string tried;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    const Choice& choice = choices[i];
    target_ = stem.string() + choice.extension;
    encoding_ = encoding_path_for(target_);
    const auto& f = choice.fourcc;
    // No hardware acceleration: the same bytes on every machine, and no
    // probing of VA-API devices that may print errors.
    const std::vector<int> parameters = {cv::VIDEOWRITER_PROP_HW_ACCELERATION, cv::VIDEO_ACCELERATION_NONE};
    if (writer_.open(encoding_.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]), fps, size,
                     parameters) &&
        writer_.isOpened()) {
      codec_name_ = choice.name;
      codec_id_ = choice.codec_id;
      fell_back_ = codec == VideoCodec::kAuto && i > 0;
      return;
    }
    remove_quietly(encoding_);
    tried += std::string(tried.empty() ? "" : "; ") + choice.name + " (fourcc " + f + ")";
  }
  throw std::runtime_error("cannot open a video writer for " + stem.string() + ": tried " + tried +
                           " through OpenCV's FFmpeg backend; is OpenCV built with FFmpeg, and FFmpeg with libx264 "
                           "or libvpx?");
}

VideoEncoder::~VideoEncoder() {
  if (writer_.isOpened()) writer_.release();
  remove_quietly(encoding_);
}

void VideoEncoder::write(const cv::Mat& bgr) {
  if (bgr.size() != size_ || bgr.type() != CV_8UC3)
    throw std::invalid_argument("video frame must be " + std::to_string(size_.width) + "x" +
                                std::to_string(size_.height) + " BGR, got " + std::to_string(bgr.cols) + "x" +
                                std::to_string(bgr.rows) + " of type " + std::to_string(bgr.type()));
  writer_.write(bgr);
  ++frames_;
}

std::filesystem::path VideoEncoder::finish() {
  writer_.release();
  write_atomically(target_, [&](const std::filesystem::path& temporary) {
    const long long packets = remux_for_streaming(encoding_, temporary);
    if (packets != frames_)
      throw std::runtime_error(target_.string() + ": the encoder wrote " + std::to_string(packets) + " of " +
                               std::to_string(frames_) + " frames");
  });
  remove_quietly(encoding_);
  return target_;
}

}  // namespace cot::render
