#pragma once
// Asynchronous readback through a ring of pixel buffer objects. The render
// thread starts a read (glReadPixels into a buffer, then a fence) and goes
// on drawing the next frame; another thread, whose context shares the
// buffers (EglContext::create_shared), waits for the fence, maps the buffer
// and copies the pixels out.

#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "app/render/gl.h"
#include "app/render/gl_object.h"

namespace cot::render {

class PixelReadback {
 public:
  // Creates `buffers` pixel buffers for RGBA frames of `width`×`height`, on
  // the current (render) context.
  PixelReadback(int width, int height, int buffers);
  // Destroy on the render context, after the reading thread is done.
  PixelReadback(const PixelReadback&) = delete;
  PixelReadback& operator=(const PixelReadback&) = delete;

  int buffers() const { return static_cast<int>(pbos_.size()); }

  // Render thread: reads the bound GL_READ_FRAMEBUFFER into buffer `slot`,
  // which must not be in use, and flushes so the other context sees it.
  void start(int slot);

  // Reading thread: waits until `slot`'s read is complete, then calls
  // `use` with the pixels (RGBA, rows top to bottom as drawn, valid only
  // during the call) and releases the buffer.
  // @throws std::runtime_error when the wait or the mapping fails.
  void finish(int slot, const std::function<void(const cv::Mat& rgba)>& use);

 private:
  int width_, height_;
  std::vector<GlBuffer> pbos_;
  std::vector<GlFence> fences_;  // the read started in each buffer, empty when none is
};

}  // namespace cot::render
