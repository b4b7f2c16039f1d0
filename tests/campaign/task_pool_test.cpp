// The campaign's task pool: a task whose solver is not reentrant never runs
// beside another such task, and while one runs the other worker goes on with
// the tasks that can run instead of waiting for its turn.
#include "campaign/task_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hst {
namespace {

using namespace std::chrono_literals;

TEST(TaskPool, DefersNonReentrantTasksWithoutBlockingAWorker) {
  std::mutex mutex;
  std::condition_variable changed;
  int reentrant_done = 0;
  std::atomic<int> exclusive_now{0}, most_exclusive{0};
  std::atomic<bool> others_ran_meanwhile{false};
  std::vector<std::string> started;

  const auto note_start = [&](const std::string& label) {
    const std::lock_guard lock(mutex);
    started.push_back(label);
  };
  const auto exclusive = [&](const std::string& label, bool wait_for_others) {
    return Task{label,
                [&, label, wait_for_others]() -> std::optional<RunStatus> {
                  note_start(label);
                  most_exclusive = std::max(most_exclusive.load(), ++exclusive_now);
                  if (wait_for_others) {  // the other worker must get the reentrant ones done
                    std::unique_lock lock(mutex);
                    others_ran_meanwhile =
                        changed.wait_for(lock, 10s, [&] { return reentrant_done == 2; });
                  }
                  --exclusive_now;
                  return RunStatus::kOk;
                },
                false};
  };
  const auto reentrant = [&](const std::string& label) {
    return Task{label, [&, label]() -> std::optional<RunStatus> {
                  note_start(label);
                  const std::lock_guard lock(mutex);
                  ++reentrant_done;
                  changed.notify_all();
                  return RunStatus::kOk;
                }};
  };
  const std::vector<Task> tasks{exclusive("ipopt 1", true), exclusive("ipopt 2", false),
                                reentrant("fast 1"), reentrant("fast 2")};
  std::atomic<int> finished{0};
  const int interrupted = run_tasks(tasks, 2, [&](const Task&, RunStatus, double) { ++finished; });

  EXPECT_EQ(interrupted, 0);
  EXPECT_EQ(finished, 4);
  EXPECT_EQ(most_exclusive, 1);
  EXPECT_EQ(reentrant_done, 2);
  ASSERT_EQ(started.size(), 4u);
  // The fast tasks ran while "ipopt 1" ran, and "ipopt 2" waited for it. Which
  // of "ipopt 1" and "fast 1" notes its start first is the scheduler's choice.
  EXPECT_TRUE(others_ran_meanwhile);
  EXPECT_EQ(started.back(), "ipopt 2");
}

TEST(TaskPool, CountsInterruptedTasksAndReportsTheOthers) {
  std::vector<Task> tasks;
  for (int i = 0; i < 6; ++i) {
    tasks.push_back({"task " + std::to_string(i), [i]() -> std::optional<RunStatus> {
                       if (i % 3 == 0) return std::nullopt;
                       return i % 2 ? RunStatus::kOk : RunStatus::kFailed;
                     }});
  }
  std::mutex mutex;
  std::vector<RunStatus> reported;
  const int interrupted = run_tasks(tasks, 3, [&](const Task&, RunStatus status, double) {
    const std::lock_guard lock(mutex);
    reported.push_back(status);
  });
  EXPECT_EQ(interrupted, 2);
  EXPECT_EQ(reported.size(), 4u);
  EXPECT_EQ(std::count(reported.begin(), reported.end(), RunStatus::kFailed), 2);
}

TEST(TaskPool, ATaskThatThrowsStopsThePoolAndTheErrorReachesTheCaller) {
  std::atomic<int> ran{0};
  std::vector<Task> tasks;
  for (int i = 0; i < 20; ++i) {
    tasks.push_back({"task " + std::to_string(i), [&, i]() -> std::optional<RunStatus> {
                       ++ran;
                       if (i == 3) throw std::runtime_error("the disk is full");
                       std::this_thread::sleep_for(10ms);  // long beside recording an error
                       return RunStatus::kOk;
                     }});
  }
  std::atomic<int> finished{0};
  try {
    run_tasks(tasks, 2, [&](const Task&, RunStatus, double) { ++finished; });
    ADD_FAILURE() << "the exception was swallowed";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the disk is full");
  }
  // Task 3 threw: the other worker stops at its next look, not after all 20
  // (it may take a task or two while the error is being recorded).
  EXPECT_LE(ran.load(), 8);
  EXPECT_EQ(finished.load(), ran.load() - 1);
}

}  // namespace
}  // namespace hst
