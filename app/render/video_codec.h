#pragma once
// The codecs a video can be written with. Apart from the encoder so that the
// options (render_options.h) name them without OpenCV.

namespace cot::render {

enum class VideoCodec {
  kAuto,  // H.264 in MP4, else VP9 in WebM
  kH264,  // H.264 in MP4 only
  kVp9,   // VP9 in WebM only
};

}  // namespace cot::render
