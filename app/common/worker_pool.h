#pragma once
// Calls that may not come back: code that is not ours (a plug-in law) runs
// in forked worker processes, so that a crash, an exit(), an endless loop or
// an allocation past a limit ends that call as a reported failure, never the
// calling process. The workers are forked, not executed: the pool is a
// library call that works the same from the `cotransport` executable and
// from any other process that links the engine (a Python module), and
// needs no program to find on disk.
//
// A worker serves requests one at a time, each a string in and a string out,
// and lives until the pool ends or it dies; a dead worker is replaced by a
// fresh fork for the next request. Before each call into foreign code the
// worker's code notes where it is (note_law_call): the robot and simulated
// time land in a page shared with the parent, which names them after a
// crash.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace cot {

// Where a run is in its laws' code: the controller call under way.
struct LawCallSite {
  long long robot = -1;  // -1 before the first call
  double time = 0.0;     // simulated seconds
};

// Records the controller call about to be made, where a worker's shared page
// is set up; does nothing in any other process (one branch).
void note_law_call(std::size_t robot, double time);

struct WorkerLimits {
  std::optional<double> seconds;         // wall time per request
  std::optional<std::size_t> memory_mb;  // address space of each worker (RLIMIT_AS)
};

// How a request ended without an answer.
struct WorkerFailure {
  enum class Kind { kSignal, kExit, kTimeout, kOutOfMemory };
  Kind kind = Kind::kSignal;
  int code = 0;               // the signal (kSignal) or the exit status (kExit)
  double seconds = 0.0;       // the time limit (kTimeout)
  std::size_t memory_mb = 0;  // the memory limit (kOutOfMemory)
  LawCallSite site;           // the last law call the worker noted

  // As results.csv's `failure` field: "signal:SIGSEGV", "exit:0", "timeout",
  // "out_of_memory".
  std::string field() const;
  // For a message: "died of SIGSEGV", "exited with status 0", "timed out
  // after 2 s", "ran out of memory (limit 512 MB)".
  std::string description() const;
  // Where it happened, from `site`: "in robot 2's controller at t = 1 s",
  // or "before its first controller call".
  std::string where() const;
};

struct WorkerOutcome {
  std::optional<std::string> answer;     // what the request's call returned
  std::optional<WorkerFailure> failure;  // otherwise
};

// What a worker does with one request. Runs in the worker process; an
// exception escaping it is the caller's bug and ends the worker (kExit 3),
// but std::bad_alloc is kOutOfMemory.
using WorkerServe = std::function<std::string(const std::string& request)>;

class WorkerPool {
 public:
  // Forks nothing yet: workers start with the first requests.
  WorkerPool(std::size_t workers, WorkerServe serve, WorkerLimits limits);
  ~WorkerPool();  // ends the workers (SIGKILL: they hold nothing of ours)
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Hands requests 0..count-1, in order, to free workers and calls
  // done(i, outcome) on this thread as each ends, in whatever order they
  // end. An exception from `request` or `done` ends the workers and passes
  // on.
  // @throws std::runtime_error when a worker cannot be forked.
  void run(std::size_t count, const std::function<std::string(std::size_t)>& request,
           const std::function<void(std::size_t, WorkerOutcome)>& done);

 private:
  struct Worker;
  void start(Worker& worker);
  void stop(Worker& worker);
  std::size_t size_;
  WorkerServe serve_;
  WorkerLimits limits_;
  std::vector<Worker> workers_;
};

// One call of `work` in a worker of its own: WorkerPool with one request.
WorkerOutcome isolated_call(const std::function<std::string()>& work, const WorkerLimits& limits);

}  // namespace cot
