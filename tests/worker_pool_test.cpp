// Worker processes (app/common/worker_pool.h): an answer comes back, and
// each way a call can end without one is a value, never the caller's end.

#include "app/common/worker_pool.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <new>
#include <vector>

namespace cot {
namespace {

TEST(WorkerPool, AnAnswerComesBackAndDeathsAreReportedAsValues) {
  EXPECT_EQ(isolated_call([] { return std::string("42"); }, {}).answer, "42");

  const WorkerOutcome crashed = isolated_call(
      [] {
        note_law_call(3, 1.5);
        ::raise(SIGSEGV);
        return std::string();
      },
      {});
  ASSERT_TRUE(crashed.failure);
  EXPECT_EQ(crashed.failure->field(), "signal:SIGSEGV");
  // The shared page names the call under way when the worker died.
  EXPECT_EQ(crashed.failure->site.robot, 3);
  EXPECT_EQ(crashed.failure->site.time, 1.5);

  const WorkerOutcome exited = isolated_call(
      [] {
        std::exit(0);
        return std::string();
      },
      {});
  ASSERT_TRUE(exited.failure);
  EXPECT_EQ(exited.failure->field(), "exit:0");

  const WorkerOutcome out_of_memory = isolated_call([]() -> std::string { throw std::bad_alloc(); }, {});
  ASSERT_TRUE(out_of_memory.failure);
  EXPECT_EQ(out_of_memory.failure->field(), "out_of_memory");
}

// Both sides of the time limit: a call of 0.05 s under a limit of 5 s is
// answered; one that never returns is ended after 0.2 s.
TEST(WorkerPool, TheTimeLimitEndsACallThatDoesNotReturnAndSparesOneThatDoes) {
  WorkerLimits limits;
  limits.seconds = 5.0;
  EXPECT_EQ(isolated_call(
                [] {
                  ::usleep(50000);
                  return std::string("done");
                },
                limits)
                .answer,
            "done");
  limits.seconds = 0.2;
  const WorkerOutcome hung = isolated_call(
      [] {
        for (;;) ::pause();
        return std::string();
      },
      limits);
  ASSERT_TRUE(hung.failure);
  EXPECT_EQ(hung.failure->field(), "timeout");
  EXPECT_EQ(hung.failure->description(), "timed out after 0.2 s");
}

// A pool of two serves every request, in any order, with a fresh worker
// after each one that died.
TEST(WorkerPool, ADeadWorkerIsReplacedForTheNextRequest) {
  WorkerPool pool(2,
                  [](const std::string& request) {
                    if (request == "die") ::raise(SIGKILL);
                    return request + "!";
                  },
                  {});
  const std::vector<std::string> requests = {"a", "die", "b", "die", "die", "c"};
  std::vector<std::string> answers(requests.size());
  pool.run(
      requests.size(), [&](std::size_t i) { return requests[i]; },
      [&](std::size_t i, WorkerOutcome outcome) {
        answers[i] = outcome.answer ? *outcome.answer : outcome.failure->field();
      });
  EXPECT_EQ(answers,
            (std::vector<std::string>{"a!", "signal:SIGKILL", "b!", "signal:SIGKILL", "signal:SIGKILL", "c!"}));
}

}  // namespace
}  // namespace cot
