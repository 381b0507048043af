#include "app/render/stream_remux.h"

#include <memory>
#include <stdexcept>
#include <string>

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
}

namespace cot::render {
namespace {

std::runtime_error av_failure(const std::filesystem::path& file, const std::string& step, int error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(error, text, sizeof text);
  return std::runtime_error(file.string() + ": " + step + " failed: " + text);
}

struct InputCloser {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct OutputCloser {
  void operator()(AVFormatContext* c) const {
    if (c->pb != nullptr) avio_closep(&c->pb);
    avformat_free_context(c);
  }
};
struct PacketFree {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};

}  // namespace

long long remux_for_streaming(const std::filesystem::path& source, const std::filesystem::path& destination) {
  // Errors come back as values and are thrown; libav's notes ("Starting
  // second pass: moving the moov atom...") are not for the user. OpenCV's
  // FFmpeg backend sets the same level, but the GStreamer one never loads it.
  av_log_set_level(AV_LOG_ERROR);
  AVFormatContext* raw_input = nullptr;
  if (const int e = avformat_open_input(&raw_input, source.c_str(), nullptr, nullptr); e < 0)
    throw av_failure(source, "opening for remux", e);
  const std::unique_ptr<AVFormatContext, InputCloser> input(raw_input);
  if (const int e = avformat_find_stream_info(input.get(), nullptr); e < 0)
    throw av_failure(source, "reading stream info", e);

  AVFormatContext* raw_output = nullptr;
  if (const int e = avformat_alloc_output_context2(&raw_output, nullptr, nullptr, destination.c_str()); e < 0)
    throw av_failure(destination, "choosing the container", e);
  const std::unique_ptr<AVFormatContext, OutputCloser> output(raw_output);
  for (unsigned i = 0; i < input->nb_streams; ++i) {
    AVStream* out = avformat_new_stream(output.get(), nullptr);
    if (out == nullptr) throw av_failure(destination, "adding a stream", AVERROR(ENOMEM));
    if (const int e = avcodec_parameters_copy(out->codecpar, input->streams[i]->codecpar); e < 0)
      throw av_failure(destination, "copying codec parameters", e);
    out->codecpar->codec_tag = 0;  // let the muxer pick its own tag for the codec
    out->time_base = input->streams[i]->time_base;
  }
  if (const int e = avio_open(&output->pb, destination.c_str(), AVIO_FLAG_WRITE); e < 0)
    throw av_failure(destination, "opening for writing", e);

  // mp4/mov: a second pass moves the moov atom to the front. Matroska/WebM:
  // cues in front of the clusters.
  AVDictionary* options = nullptr;
  const std::string format = output->oformat->name;
  if (format.find("mp4") != std::string::npos || format.find("mov") != std::string::npos)
    av_dict_set(&options, "movflags", "+faststart", 0);
  else if (format.find("webm") != std::string::npos || format.find("matroska") != std::string::npos)
    av_dict_set(&options, "cues_to_front", "1", 0);
  const int header = avformat_write_header(output.get(), &options);
  const int ignored_options = av_dict_count(options);  // those the muxer did not take
  av_dict_free(&options);
  if (header < 0) throw av_failure(destination, "writing the header", header);
  if (ignored_options != 0)
    throw std::runtime_error(destination.string() + ": the " + format + " muxer does not take the streaming option");

  const std::unique_ptr<AVPacket, PacketFree> packet(av_packet_alloc());
  if (!packet) throw av_failure(destination, "allocating a packet", AVERROR(ENOMEM));
  long long video_packets = 0;
  while (true) {
    const int e = av_read_frame(input.get(), packet.get());
    if (e == AVERROR_EOF) break;
    if (e < 0) throw av_failure(source, "reading a packet", e);
    const AVStream* in = input->streams[packet->stream_index];
    const AVStream* out = output->streams[packet->stream_index];
    if (in->codecpar->codec_type == AVMEDIA_TYPE_VIDEO) ++video_packets;
    av_packet_rescale_ts(packet.get(), in->time_base, out->time_base);
    packet->pos = -1;
    if (const int w = av_interleaved_write_frame(output.get(), packet.get()); w < 0)
      throw av_failure(destination, "writing a packet", w);
  }
  if (const int e = av_write_trailer(output.get()); e < 0) throw av_failure(destination, "finishing the file", e);
  if (const int e = avio_closep(&output->pb); e < 0) throw av_failure(destination, "closing", e);
  return video_packets;
}

}  // namespace cot::render
