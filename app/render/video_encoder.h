#pragma once
// A video file written frame by frame through OpenCV's VideoWriter: H.264
// in MP4 (yuv420p), or VP9 in WebM when H.264 is not available. H.264 goes
// through GStreamer's x264enc at preset veryfast when GStreamer has it, else
// through OpenCV's FFmpeg backend (fourcc avc1), which opens x264 with no
// options (preset medium: about 1.6 times the CPU per frame). Frames go to a hidden temporary file beside the target;
// only finish() remuxes it for streaming (stream_remux.h) and renames it into place. An encoder destroyed without
// finish() (an error anywhere in the pipeline) removes its temporary file, and a crash leaves only that hidden file:
// never a truncated video under the target's name.

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "app/render/video_codec.h"

namespace cot::render {

// Which of OpenCV's backends may encode H.264 (VP9 always goes through FFmpeg).
enum class H264Backend {
  kAny,        // GStreamer, else FFmpeg
  kGStreamer,  // appsrc ! x264enc ! mp4mux
  kFfmpeg,     // fourcc avc1
};

class VideoEncoder {
 public:
  // `stem`: the target without extension; ".mp4" or ".webm" is added.
  // @throws std::runtime_error when no allowed codec opens, naming each tried.
  VideoEncoder(const std::filesystem::path& stem, cv::Size size, int fps, VideoCodec codec,
               H264Backend backend = H264Backend::kAny);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // @throws std::invalid_argument for a frame of another size or type than BGR 8-bit.
  void write(const cv::Mat& bgr);

  // Closes the encoder, checks that every frame reached the file, moves the
  // index to the front and renames the file into place; returns its path.
  // @throws std::runtime_error when any of that fails (nothing is left behind).
  std::filesystem::path finish();

  const std::filesystem::path& target() const { return target_; }
  // "H.264 in MP4" or "VP9 in WebM".
  const std::string& codec_name() const { return codec_name_; }
  // "h264" or "vp9", as ffprobe names the codec.
  const std::string& codec_id() const { return codec_id_; }
  // "GStreamer x264enc" or "FFmpeg".
  const std::string& backend_name() const { return backend_name_; }
  // True when kAuto had to fall back from H.264 to VP9.
  bool fell_back() const { return fell_back_; }
  long long frames_written() const { return frames_; }

 private:
  cv::Size size_;
  cv::VideoWriter writer_;
  std::filesystem::path target_;
  std::filesystem::path encoding_;  // temporary file the writer fills
  std::string codec_name_;
  std::string codec_id_;
  std::string backend_name_;
  bool planar_input_ = false;  // the writer takes I420 (as one 8-bit plane 1.5 times as tall), not BGR
  cv::Mat planar_;             // this frame in I420
  bool fell_back_ = false;
  long long frames_ = 0;
};

}  // namespace cot::render
