// Runs a list of tasks on a pool of threads. A task whose back end is not
// reentrant (Ipopt with MUMPS) never runs beside another such task; while
// one runs, the others are deferred and the workers take the next task that
// can run, so no worker blocks on a lock.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "experiments/run_status.hpp"

namespace hst {

struct Task {
  std::string label;
  // The run's status, or nullopt when it was interrupted and wrote nothing.
  std::function<std::optional<RunStatus>()> run;
  bool reentrant = true;
};

using TaskFinished = std::function<void(const Task&, RunStatus, double seconds)>;

// Calls `finished` (from the worker's thread) after each task that was not
// interrupted; returns how many were interrupted. A task that throws stops
// the pool: no task starts after it, the running ones finish, and the
// exception is rethrown here. Runs on fewer threads than `jobs` when the
// machine starts no more.
int run_tasks(const std::vector<Task>& tasks, int jobs, const TaskFinished& finished);

}  // namespace hst
