#include "app/render/pixel_readback.h"

#include <stdexcept>
#include <string>

#include "app/render/gl_check.h"

namespace cot::render {

PixelReadback::PixelReadback(int width, int height, int buffers)
    : width_(width),
      height_(height),
      pbos_(static_cast<std::size_t>(buffers), 0),
      fences_(static_cast<std::size_t>(buffers), nullptr) {
  glGenBuffers(buffers, pbos_.data());
  const auto bytes = static_cast<GLsizeiptr>(width) * height * 4;
  for (const GLuint pbo : pbos_) {
    glBindBuffer(GL_PIXEL_PACK_BUFFER, pbo);
    glBufferData(GL_PIXEL_PACK_BUFFER, bytes, nullptr, GL_STREAM_READ);
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  check_gl("creating pixel buffers");
}

PixelReadback::~PixelReadback() {
  for (GLsync fence : fences_)
    if (fence != nullptr) glDeleteSync(fence);
  glDeleteBuffers(static_cast<GLsizei>(pbos_.size()), pbos_.data());
}

void PixelReadback::start(int slot) {
  glBindBuffer(GL_PIXEL_PACK_BUFFER, pbos_.at(static_cast<std::size_t>(slot)));
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  fences_[static_cast<std::size_t>(slot)] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  // The reading thread's glClientWaitSync can flush only its own context.
  glFlush();
  check_gl("starting a pixel read");
}

void PixelReadback::finish(int slot, const std::function<void(const cv::Mat& rgba)>& use) {
  const auto index = static_cast<std::size_t>(slot);
  GLsync fence = fences_.at(index);
  fences_[index] = nullptr;
  if (fence == nullptr) throw std::runtime_error("pixel buffer " + std::to_string(slot) + " has no read started");
  const GLuint64 timeout_ns = 60'000'000'000;  // a frame that takes a minute is a hung driver
  const GLenum waited = glClientWaitSync(fence, GL_SYNC_FLUSH_COMMANDS_BIT, timeout_ns);
  glDeleteSync(fence);
  if (waited != GL_ALREADY_SIGNALED && waited != GL_CONDITION_SATISFIED)
    throw std::runtime_error("waiting for a pixel read: glClientWaitSync returned 0x" + std::to_string(waited) +
                             (waited == GL_TIMEOUT_EXPIRED ? " (timed out)" : ""));
  glBindBuffer(GL_PIXEL_PACK_BUFFER, pbos_[index]);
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
