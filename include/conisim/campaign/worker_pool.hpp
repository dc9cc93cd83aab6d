#pragma once
// Worker processes for a campaign: MUMPS is not thread-safe (docs/mpc.md), so trials run in
// forked workers. A free worker takes the next task from a counter in anonymous shared memory
// (made before the forks), so long and short trials balance across workers. A worker dies with
// its parent, whatever kills the parent (PR_SET_PDEATHSIG), so no trial runs on unwatched.
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "conisim/core/fields.hpp"

namespace conisim {

struct WorkerPoolOptions {
  int jobs = 1;                          // worker processes (at most one per task)
  std::function<bool()> stop_requested;  // polled by the parent; true: the workers are sent SIGTERM
  double progress_period_s = 5.0;        // `progress` is called this often
  std::function<void(std::int64_t finished, double elapsed_s)> progress;  // in the parent
  /// How a worker is started; empty: ::fork. Tests inject a failing fork here.
  std::function<pid_t()> fork_process;
  /// Called first in each worker (the child): e.g. to close what only the parent may hold.
  std::function<void()> in_worker;
  /// Called in the parent when a worker dies of a signal while running task `index` (a plugin's
  /// segfault, an abort): true when the task's end was recorded, so that it counts as finished
  /// and a new worker takes the dead one's place; false (or none): the pool ends worker_failed.
  std::function<bool(std::int64_t index, int signal)> on_crash;
};

/// How the pool ended.
enum class PoolStatus {
  completed,      // every task ran (or a worker gave up: see failed_workers)
  stopped,        // stop_requested() turned true: the workers were sent SIGTERM
  fork_failed,    // a worker could not be started: the ones started were stopped and waited for
  worker_failed,  // a worker's task returned false, or a worker died of a signal or exited abnormally
};
inline constexpr EnumLabel<PoolStatus> kPoolStatusLabels[] = {{PoolStatus::completed, "completed"},
                                                              {PoolStatus::stopped, "stopped"},
                                                              {PoolStatus::fork_failed, "fork_failed"},
                                                              {PoolStatus::worker_failed, "worker_failed"}};
inline std::span<const EnumLabel<PoolStatus>> enum_labels(PoolStatus) { return kPoolStatusLabels; }

struct WorkerPoolSummary {
  std::int64_t finished = 0;  // tasks whose `task` returned true in this invocation
  PoolStatus status = PoolStatus::completed;
  int failed_workers = 0;          // workers that ended other than by finishing (or by the stop's SIGTERM)
  std::int64_t crashed_tasks = 0;  // tasks whose worker died of a signal, recorded by on_crash
  std::string message;             // what went wrong, for every status but completed
};

/// Runs task(i) for every i in [0, tasks) in forked workers and waits for every worker it
/// started, whatever happens. `task` runs in a worker (a child process: it may only communicate
/// through files); false ends that worker (worker_failed). Throws InputError only when the
/// shared counter cannot be mapped, before any worker starts.
WorkerPoolSummary run_worker_pool(std::int64_t tasks, const std::function<bool(std::int64_t)>& task,
                                  const WorkerPoolOptions& options);

}  // namespace conisim
