#include "app/render/video_encoder.h"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "app/common/atomic_file.h"
#include "app/render/stream_remux.h"

namespace cot::render {
namespace {

// One way to write the video: a container, a codec and the backend that encodes it.
struct Choice {
  const char* extension;
  const char* name;
  const char* codec_id;
  const char* backend_name;
  bool planar_input;
};

const Choice kGStreamerH264{".mp4", "H.264 in MP4", "h264", "GStreamer x264enc", true};
const Choice kFfmpegH264{".mp4", "H.264 in MP4", "h264", "FFmpeg", false};
const Choice kFfmpegVp9{".webm", "VP9 in WebM", "vp9", "FFmpeg", false};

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

// A value in double quotes for gst_parse_launch, which takes \" and \\ inside.
std::string gst_quoted(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

// x264 at preset veryfast, with what FFmpeg's libx264 uses by default
// otherwise: constant quality 23, a key frame at least every 250 frames
// (x264's own default; one every 12 made files 7 times larger). OpenCV's
// GStreamer writer feeds BGR or GRAY8 only, and videoconvert's BGR to I420
// costs more than the encoder saves, so frames go in as I420 already,
// announced as GRAY8 1.5 times as tall (the same bytes), and capssetter
// says what they are. The encoder is the largest cost of a frame
// (docs/benchmarks.md, "Video rendering"): x264's sub-pixel refinement at
// its fastest (subme 1, veryfast's is 2) takes a fifth off its CPU for a
// file about 7 % larger, and one encoding thread instead of x264's three
// frame threads another tenth for the same bytes (at under 3 ms a frame,
// one thread keeps ahead of the drawing).
std::string x264_pipeline(const std::filesystem::path& file, cv::Size size, int fps) {
  const std::string caps = "video/x-raw,format=I420,width=" + std::to_string(size.width) +
                           ",height=" + std::to_string(size.height) + ",framerate=" + std::to_string(fps) + "/1";
  return "appsrc ! capssetter replace=true caps=" + gst_quoted(caps) +
         " ! x264enc speed-preset=veryfast subme=1 pass=qual quantizer=23 threads=1"
         " ! video/x-h264,profile=high ! mp4mux ! filesink location=" +
         gst_quoted(file.string());
}

bool open_writer(cv::VideoWriter& writer, const Choice& choice, const std::filesystem::path& file, cv::Size size,
                 int fps) {
  // OpenCV logs on stderr each backend or element that is missing (as an
  // error, with an exception's text); a missing one is a fallback here, not
  // something to tell the user, and when every choice fails the exception
  // below names them all.
  const auto level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  bool opened = false;
  if (choice.planar_input) {
    opened = writer.open(x264_pipeline(file, size, fps), cv::CAP_GSTREAMER, 0, fps,
                         cv::Size(size.width, size.height * 3 / 2), false);
  } else {
    const char* f = choice.codec_id == std::string("vp9") ? "VP90" : "avc1";
    // No hardware acceleration: the same bytes on every machine, and no
    // probing of VA-API devices that may print errors.
    const std::vector<int> parameters = {cv::VIDEOWRITER_PROP_HW_ACCELERATION, cv::VIDEO_ACCELERATION_NONE};
    opened = writer.open(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]), fps, size,
                         parameters);
  }
  cv::utils::logging::setLogLevel(level);
  return opened && writer.isOpened();
}

}  // namespace

VideoEncoder::VideoEncoder(const std::filesystem::path& stem, cv::Size size, int fps, VideoCodec codec,
                           H264Backend backend)
    : size_(size) {
  if (size.width <= 0 || size.height <= 0 || size.width % 2 != 0 || size.height % 2 != 0)
    throw std::invalid_argument("video size must be positive and even (yuv420p), got " + std::to_string(size.width) +
                                "x" + std::to_string(size.height));
  std::vector<Choice> choices;
  if (codec != VideoCodec::kVp9) {
    if (backend != H264Backend::kFfmpeg) choices.push_back(kGStreamerH264);
    if (backend != H264Backend::kGStreamer) choices.push_back(kFfmpegH264);
  }
  if (codec != VideoCodec::kH264) choices.push_back(kFfmpegVp9);
  std::string tried;
  for (const Choice& choice : choices) {
    target_ = stem.string() + choice.extension;
    encoding_ = encoding_path_for(target_);
    if (open_writer(writer_, choice, encoding_, size, fps)) {
      codec_name_ = choice.name;
      codec_id_ = choice.codec_id;
      backend_name_ = choice.backend_name;
      planar_input_ = choice.planar_input;
      fell_back_ = codec == VideoCodec::kAuto && codec_id_ != "h264";
      return;
    }
    remove_quietly(encoding_);
    tried += std::string(tried.empty() ? "" : "; ") + choice.name + " through " + choice.backend_name;
  }
  throw std::runtime_error("cannot open a video writer for " + stem.string() + ": tried " + tried +
                           "; is OpenCV built with FFmpeg, and FFmpeg with libx264 or libvpx?");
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
  if (planar_input_) {
    cv::cvtColor(bgr, planar_, cv::COLOR_BGR2YUV_I420);
    writer_.write(planar_);
  } else {
    writer_.write(bgr);
  }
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
