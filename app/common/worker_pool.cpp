#include "app/common/worker_pool.h"

#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <new>
#include <stdexcept>

namespace cot {

namespace {

using Clock = std::chrono::steady_clock;

// The page a worker shares with the parent. Written by the worker only;
// read by the parent once the worker is dead.
struct SharedPage {
  LawCallSite site;
  // Set when the worker died of a signal while errno said ENOMEM: an
  // allocation had just failed under the memory limit (a C law that gets
  // NULL from malloc and writes through it, or aborts).
  int allocation_failed = 0;
};

SharedPage* g_worker_page = nullptr;  // set in a worker process only

// Frames on the socket: 8 bytes of length, then the bytes. An answer's
// first byte says what it is.
constexpr char kAnswer = 'A';
constexpr char kOutOfMemory = 'M';

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool write_frame(int fd, const std::string& bytes) {
  char length[8];
  const std::uint64_t size = bytes.size();
  for (int i = 0; i < 8; ++i) length[i] = static_cast<char>(size >> (8 * i));
  return write_all(fd, length, 8) && write_all(fd, bytes.data(), bytes.size());
}

// The frame at the start of `buffer` when it is whole.
std::optional<std::string> take_frame(std::string* buffer) {
  if (buffer->size() < 8) return std::nullopt;
  std::uint64_t size = 0;
  for (int i = 0; i < 8; ++i) size |= static_cast<std::uint64_t>(static_cast<unsigned char>((*buffer)[i])) << (8 * i);
  if (buffer->size() - 8 < size) return std::nullopt;
  std::string frame = buffer->substr(8, size);
  buffer->erase(0, 8 + size);
  return frame;
}

// A worker reads its requests blocking: it has nothing else to do.
std::optional<std::string> read_frame_blocking(int fd) {
  std::string buffer;
  char chunk[65536];
  for (;;) {
    if (auto frame = take_frame(&buffer)) return frame;
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::nullopt;
    buffer.append(chunk, static_cast<std::size_t>(n));
  }
}

void note_allocation_failure(int signal_number) {
  if (errno == ENOMEM && g_worker_page) g_worker_page->allocation_failed = 1;
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

// The deaths an allocation that failed under RLIMIT_AS leads to in C code.
void catch_deaths_after_failed_allocations() {
  static char alternate_stack[65536];
  stack_t stack{};
  stack.ss_sp = alternate_stack;
  stack.ss_size = sizeof alternate_stack;
  ::sigaltstack(&stack, nullptr);
  struct sigaction action {};
  action.sa_handler = note_allocation_failure;
  action.sa_flags = SA_ONSTACK;
  for (const int s : {SIGSEGV, SIGBUS, SIGABRT}) ::sigaction(s, &action, nullptr);
}

[[noreturn]] void serve_requests(int fd, const WorkerServe& serve, const WorkerLimits& limits) {
  if (limits.memory_mb) {
    const rlim_t bytes = static_cast<rlim_t>(*limits.memory_mb) << 20;
    const rlimit limit{bytes, bytes};
    ::setrlimit(RLIMIT_AS, &limit);
    catch_deaths_after_failed_allocations();
  }
  while (const auto request = read_frame_blocking(fd)) {
    std::string answer(1, kAnswer);
    try {
      answer += serve(*request);
    } catch (const std::bad_alloc&) {
      answer.assign(1, kOutOfMemory);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "worker: %s\n", e.what());
      ::_exit(3);
    }
    // What the call printed goes out before the parent hears of its end.
    std::cout.flush();
    std::fflush(nullptr);
    if (!write_frame(fd, answer)) break;
  }
  // Never back into the caller's stack or its atexit handlers: the worker
  // is a copy of the parent, whose buffers and handlers are not its own.
  ::_exit(0);
}

const char* signal_name(int signal_number) {
  const char* abbreviation = ::sigabbrev_np(signal_number);
  return abbreviation ? abbreviation : nullptr;
}

}  // namespace

void note_law_call(std::size_t robot, double time) {
  if (!g_worker_page) return;
  g_worker_page->site.robot = static_cast<long long>(robot);
  g_worker_page->site.time = time;
}

std::string WorkerFailure::field() const {
  switch (kind) {
    case Kind::kSignal: {
      const char* name = signal_name(code);
      return "signal:" + (name ? std::string("SIG") + name : std::to_string(code));
    }
    case Kind::kExit:
      return "exit:" + std::to_string(code);
    case Kind::kTimeout:
      return "timeout";
    case Kind::kOutOfMemory:
      return "out_of_memory";
  }
  return {};
}

std::string WorkerFailure::description() const {
  char limit[32];
  switch (kind) {
    case Kind::kSignal: {
      const char* name = signal_name(code);
      return "died of " + (name ? std::string("SIG") + name : "signal " + std::to_string(code)) + " (" +
             ::strsignal(code) + ")";
    }
    case Kind::kExit:
      return "exited with status " + std::to_string(code);
    case Kind::kTimeout:
      std::snprintf(limit, sizeof limit, "%g", seconds);
      return std::string("timed out after ") + limit + " s";
    case Kind::kOutOfMemory:
      return "ran out of memory (limit " + std::to_string(memory_mb) + " MB)";
  }
  return {};
}

std::string WorkerFailure::where() const {
  if (site.robot < 0) return "before its first controller call";
  char time[32];
  std::snprintf(time, sizeof time, "%.6g", site.time);
  return "in robot " + std::to_string(site.robot) + "'s controller at t = " + time + " s";
}

struct WorkerPool::Worker {
  pid_t pid = -1;
  int fd = -1;
  SharedPage* page = nullptr;
  std::optional<std::size_t> request;  // the one under way
  Clock::time_point deadline;
  std::string buffer;  // the answer as it arrives
};

WorkerPool::WorkerPool(std::size_t workers, WorkerServe serve, WorkerLimits limits)
    : size_(workers == 0 ? 1 : workers), serve_(std::move(serve)), limits_(limits), workers_(size_) {}

WorkerPool::~WorkerPool() {
  for (auto& w : workers_) stop(w);
}

void WorkerPool::start(Worker& worker) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
    throw std::runtime_error(std::string("cannot make a worker's socket: ") + ::strerror(errno));
  void* page = ::mmap(nullptr, sizeof(SharedPage), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (page == MAP_FAILED) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("cannot map a worker's page: ") + ::strerror(errno));
  }
  worker.page = new (page) SharedPage();
  // Text buffered here would otherwise be printed by the worker too.
  std::cout.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    ::munmap(page, sizeof(SharedPage));
    worker.page = nullptr;
    throw std::runtime_error(std::string("cannot fork a worker: ") + ::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    for (const auto& other : workers_)
      if (other.fd >= 0) ::close(other.fd);
    g_worker_page = worker.page;
    serve_requests(fds[1], serve_, limits_);
  }
  ::close(fds[1]);
  worker.pid = pid;
  worker.fd = fds[0];
  worker.buffer.clear();
}

void WorkerPool::stop(Worker& worker) {
  if (worker.pid > 0) {
    ::kill(worker.pid, SIGKILL);
    while (::waitpid(worker.pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  if (worker.fd >= 0) ::close(worker.fd);
  if (worker.page) ::munmap(worker.page, sizeof(SharedPage));
  worker = Worker{};
}

void WorkerPool::run(std::size_t count, const std::function<std::string(std::size_t)>& request,
                     const std::function<void(std::size_t, WorkerOutcome)>& done) {
  // How a worker that stopped answering ended: reaped, then replaced on its next request.
  const auto failed = [&](Worker& w, std::optional<WorkerFailure> timed_out) {
    WorkerFailure failure = timed_out.value_or(WorkerFailure{});
    failure.site = w.page->site;
    if (!timed_out) {
      int status = 0;
      while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
      w.pid = -1;
      if (WIFSIGNALED(status)) {
        failure.kind = WorkerFailure::Kind::kSignal;
        failure.code = WTERMSIG(status);
        if (limits_.memory_mb && w.page->allocation_failed) failure.kind = WorkerFailure::Kind::kOutOfMemory;
      } else {
        failure.kind = WorkerFailure::Kind::kExit;
        failure.code = WEXITSTATUS(status);
      }
    }
    failure.memory_mb = limits_.memory_mb.value_or(0);
    const std::size_t index = *w.request;
    stop(w);
    done(index, WorkerOutcome{std::nullopt, failure});
  };
  try {
    std::size_t next = 0, busy = 0;
    while (next < count || busy > 0) {
      for (auto& w : workers_) {
        if (w.request || next >= count) continue;
        if (w.pid < 0) start(w);
        w.request = next++;
        ++busy;
        w.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(limits_.seconds.value_or(0.0)));
        // A worker that died idle is found dead by poll below.
        write_frame(w.fd, request(*w.request));
      }
      std::vector<pollfd> polled;
      std::vector<Worker*> polled_workers;
      std::optional<Clock::time_point> first_deadline;
      for (auto& w : workers_) {
        if (!w.request) continue;
        polled.push_back({w.fd, POLLIN, 0});
        polled_workers.push_back(&w);
        if (limits_.seconds && (!first_deadline || w.deadline < *first_deadline)) first_deadline = w.deadline;
      }
      int wait_ms = -1;
      if (first_deadline) {
        const auto left = std::chrono::ceil<std::chrono::milliseconds>(*first_deadline - Clock::now()).count();
        wait_ms = static_cast<int>(std::max<long long>(0, std::min<long long>(left, 1 << 30)));
      }
      if (::poll(polled.data(), polled.size(), wait_ms) < 0 && errno != EINTR)
        throw std::runtime_error(std::string("cannot wait for the workers: ") + ::strerror(errno));
      for (std::size_t k = 0; k < polled.size(); ++k) {
        Worker& w = *polled_workers[k];
        if (polled[k].revents != 0) {
          char chunk[65536];
          const ssize_t n = ::read(w.fd, chunk, sizeof chunk);
          if (n < 0 && errno == EINTR) continue;
          if (n <= 0) {
            --busy;
            failed(w, std::nullopt);
            continue;
          }
          w.buffer.append(chunk, static_cast<std::size_t>(n));
          if (auto frame = take_frame(&w.buffer)) {
            const std::size_t index = *w.request;
            w.request.reset();
            --busy;
            WorkerOutcome outcome;
            if (!frame->empty() && (*frame)[0] == kAnswer) {
              outcome.answer = frame->substr(1);
            } else {
              WorkerFailure failure;
              failure.kind = WorkerFailure::Kind::kOutOfMemory;
              failure.memory_mb = limits_.memory_mb.value_or(0);
              failure.site = w.page->site;
              outcome.failure = failure;
            }
            done(index, std::move(outcome));
          }
        } else if (limits_.seconds && Clock::now() >= w.deadline) {
          --busy;
          WorkerFailure timeout;
          timeout.kind = WorkerFailure::Kind::kTimeout;
          timeout.seconds = *limits_.seconds;
          failed(w, timeout);
        }
      }
    }
  } catch (...) {
    for (auto& w : workers_) stop(w);
    throw;
  }
}

WorkerOutcome isolated_call(const std::function<std::string()>& work, const WorkerLimits& limits) {
  WorkerOutcome result;
  WorkerPool pool(
      1, [&](const std::string&) { return work(); }, limits);
  pool.run(
      1, [](std::size_t) { return std::string(); },
      [&](std::size_t, WorkerOutcome outcome) { result = std::move(outcome); });
  return result;
}

}  // namespace cot
