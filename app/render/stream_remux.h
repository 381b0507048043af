#pragma once
// Rewrites a finished video file so that a browser can start playing it
// before the whole file has arrived: MP4 gets its index (the moov atom) in
// front of the media data, WebM its cues. Packets are copied, not
// re-encoded. OpenCV's FFmpeg writer cannot do this itself: it opens the
// muxer with no options, so its MP4s end with the moov atom.

#include <filesystem>

namespace cot::render {

// Copies every packet of `source` into `destination` (container chosen by
// its extension) and returns how many video packets were copied.
// @throws std::runtime_error naming the file, the step and FFmpeg's error.
long long remux_for_streaming(const std::filesystem::path& source, const std::filesystem::path& destination);

}  // namespace cot::render
