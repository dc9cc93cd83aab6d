#pragma once
// Worker processes for a campaign: MUMPS is not thread-safe (docs/mpc.md), so trials run in
// forked workers. A free worker takes the next task from a counter in anonymous shared memory
// (made before the forks), so long and short trials balance across workers.
#include <cstdint>
#include <functional>

namespace conisim {

struct WorkerPoolOptions {
  int jobs = 1;                          // worker processes (at most one per task)
  std::function<bool()> stop_requested;  // polled by the parent; true: the workers are sent SIGTERM
  double progress_period_s = 5.0;        // `progress` is called this often
  std::function<void(std::int64_t finished, double elapsed_s)> progress;  // in the parent
};

struct WorkerPoolSummary {
  std::int64_t finished = 0;  // tasks whose `task` returned in this invocation
  bool stopped = false;       // stop_requested() turned true: the workers were sent SIGTERM
};

/// Runs task(i) for every i in [0, tasks) in forked workers and waits for them. `task` runs in a
/// worker (a child process: it may only communicate through files); false ends that worker.
/// Throws InputError when the shared counter cannot be mapped or a fork fails.
WorkerPoolSummary run_worker_pool(std::int64_t tasks, const std::function<bool(std::int64_t)>& task,
                                  const WorkerPoolOptions& options);

}  // namespace conisim
