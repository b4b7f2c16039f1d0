#include "campaign/task_pool.hpp"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>

namespace hst {

int run_tasks(const std::vector<Task>& tasks, int jobs, const TaskFinished& finished) {
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<bool> taken(tasks.size(), false);
  std::size_t first_open = 0;  // every task before it is taken
  bool exclusive_running = false;
  int interrupted = 0;
  std::exception_ptr error;  // the first task that threw: no task starts after it

  // Under the lock: the first task not taken that may start now.
  const auto next_runnable = [&] {
    for (std::size_t i = first_open; i < tasks.size(); ++i) {
      if (!taken[i] && (tasks[i].reentrant || !exclusive_running)) return i;
    }
    return kNone;
  };
  const auto worker = [&] {
    for (;;) {
      std::unique_lock lock(mutex);
      std::size_t i = kNone;
      changed.wait(lock, [&] {
        i = next_runnable();
        return i != kNone || first_open == tasks.size() || error;
      });
      if (i == kNone || error) return;  // every task is taken, or one failed
      taken[i] = true;
      while (first_open < tasks.size() && taken[first_open]) ++first_open;
      const Task& task = tasks[i];
      if (!task.reentrant) exclusive_running = true;
      lock.unlock();

      const auto start = std::chrono::steady_clock::now();
      std::optional<RunStatus> status;
      std::exception_ptr thrown;
      try {
        status = task.run();
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (status) finished(task, *status, seconds);
      } catch (...) {
        thrown = std::current_exception();
      }

      lock.lock();
      if (thrown && !error) error = thrown;
      if (!status && !thrown) ++interrupted;
      if (!task.reentrant) exclusive_running = false;
      changed.notify_all();
    }
  };
  std::vector<std::thread> threads;
  try {
    for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  } catch (const std::system_error&) {
    // The machine starts no more threads: go on with those it started.
  }
  worker();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return interrupted;
}

}  // namespace hst
