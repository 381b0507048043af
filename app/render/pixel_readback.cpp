#include "app/render/pixel_readback.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "app/render/gl_check.h"

namespace cot::render {

PixelReadback::PixelReadback(int width, int height, int buffers)
    : width_(width), height_(height), fences_(static_cast<std::size_t>(buffers)) {
  const auto bytes = static_cast<GLsizeiptr>(width) * height * 4;
  for (int i = 0; i < buffers; ++i) {
    pbos_.push_back(make_buffer());
    glBindBuffer(GL_PIXEL_PACK_BUFFER, pbos_.back().get());
    glBufferData(GL_PIXEL_PACK_BUFFER, bytes, nullptr, GL_STREAM_READ);
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  check_gl("creating pixel buffers");
}

void PixelReadback::start(int slot) {
  glBindBuffer(GL_PIXEL_PACK_BUFFER, pbos_.at(static_cast<std::size_t>(slot)).get());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  fences_[static_cast<std::size_t>(slot)] = GlFence(glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0));
  // The reading thread's glClientWaitSync can flush only its own context.
  glFlush();
  check_gl("starting a pixel read");
}

void PixelReadback::finish(int slot, const std::function<void(const cv::Mat& rgba)>& use) {
  const auto index = static_cast<std::size_t>(slot);
  const GlFence fence = std::move(fences_.at(index));
  if (!fence) throw std::runtime_error("pixel buffer " + std::to_string(slot) + " has no read started");
  const GLuint64 timeout_ns = 60'000'000'000;  // a frame that takes a minute is a hung driver
  const GLenum waited = glClientWaitSync(fence.get(), GL_SYNC_FLUSH_COMMANDS_BIT, timeout_ns);
  if (waited != GL_ALREADY_SIGNALED && waited != GL_CONDITION_SATISFIED)
    throw std::runtime_error("waiting for a pixel read: glClientWaitSync returned 0x" + std::to_string(waited) +
                             (waited == GL_TIMEOUT_EXPIRED ? " (timed out)" : ""));
  glBindBuffer(GL_PIXEL_PACK_BUFFER, pbos_[index].get());
  const auto bytes = static_cast<GLsizeiptr>(width_) * height_ * 4;
  void* pixels = glMapBufferRange(GL_PIXEL_PACK_BUFFER, 0, bytes, GL_MAP_READ_BIT);
  if (pixels == nullptr) {
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    check_gl("glMapBufferRange of a pixel buffer");
    throw std::runtime_error("glMapBufferRange of a pixel buffer returned null");
  }
  try {
    use(cv::Mat(height_, width_, CV_8UC4, pixels));
  } catch (...) {
    glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    throw;
  }
  const GLboolean intact = glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  if (intact != GL_TRUE) throw std::runtime_error("pixel buffer was corrupted while mapped (glUnmapBuffer)");
  check_gl("reading a pixel buffer");
}

}  // namespace cot::render
