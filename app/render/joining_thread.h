#pragma once
// A thread that is always joined: when it goes out of scope still running
// (something threw between starting it and joining it, even while starting
// a second thread), the destructor first calls `stop`, which must make the
// thread's body return (close its queues), then joins. A std::thread that is
// destroyed unjoined calls std::terminate instead.

#include <functional>
#include <thread>
#include <utility>

namespace cot::render {

class JoiningThread {
 public:
  // @throws std::system_error when the thread cannot be started.
  JoiningThread(std::function<void()> body, std::function<void()> stop)
      : stop_(std::move(stop)), thread_(std::move(body)) {}
  ~JoiningThread() {
    if (thread_.joinable()) {
      stop_();
      thread_.join();
    }
  }
  JoiningThread(const JoiningThread&) = delete;
  JoiningThread& operator=(const JoiningThread&) = delete;

  // Waits for the body to return on its own.
  void join() { thread_.join(); }

 private:
  std::function<void()> stop_;
  std::thread thread_;
};

}  // namespace cot::render
