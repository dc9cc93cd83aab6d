#include "conisim/campaign/worker_pool.hpp"

#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "conisim/core/fields.hpp"

namespace conisim {

namespace {
// A worker's slot in shared memory: the task it is running (-1: none), so that when it dies the
// parent knows which task died with it.
constexpr int kMaxSlots = 1024;
}  // namespace

WorkerPoolSummary run_worker_pool(std::int64_t tasks, const std::function<bool(std::int64_t)>& task,
                                  const WorkerPoolOptions& opt) {
  // `next` is the next task to take; `finished` counts the tasks done in this invocation.
  struct Shared {
    std::atomic<std::int64_t> next{0}, finished{0};
    std::atomic<std::int64_t> running[kMaxSlots];
  };
  static_assert(std::atomic<std::int64_t>::is_always_lock_free, "a process-shared counter must be lock-free");
  void* shared = ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw InputError(std::string("mmap failed: ") + std::strerror(errno));
  auto* counters = new (shared) Shared();
  for (auto& r : counters->running) r.store(-1);
  const int jobs = static_cast<int>(std::min<std::int64_t>({opt.jobs, std::max<std::int64_t>(1, tasks), kMaxSlots}));
  const pid_t parent = ::getpid();
  WorkerPoolSummary s;
  std::vector<pid_t> workers(static_cast<std::size_t>(jobs), 0);  // by slot; 0: not running
  // Starts a worker in `slot`; false when fork failed (the summary says so).
  auto start = [&](int slot) {
    const pid_t pid = opt.fork_process ? opt.fork_process() : ::fork();
    if (pid < 0) {
      s.status = PoolStatus::fork_failed;
      s.message = std::string("cannot start worker ") + std::to_string(slot + 1) + " of " + std::to_string(jobs) +
                  " (fork: " + std::strerror(errno) + ")";
      return false;
    }
    if (pid == 0) {
      // The worker dies with its parent, whatever kills the parent; if that already happened
      // between fork and prctl, it ends now.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) _exit(3);
      if (opt.in_worker) opt.in_worker();
      // A worker dies of SIGINT and SIGTERM (the parent's stop sends SIGTERM): whatever handler
      // the parent process installed is not the worker's.
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      for (std::int64_t i = counters->next.fetch_add(1); i < tasks; i = counters->next.fetch_add(1)) {
        counters->running[slot].store(i);
        if (!task(i)) _exit(4);
        counters->running[slot].store(-1);
        counters->finished.fetch_add(1);
      }
      _exit(0);
    }
    workers[static_cast<std::size_t>(slot)] = pid;
    return true;
  };
  for (int w = 0; w < jobs && tasks > 0; ++w) {
    if (!start(w)) {
      for (pid_t started : workers)
        if (started > 0) ::kill(started, SIGTERM);
      break;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto last_report = t0;
  while (true) {
    int status = 0;
    const pid_t p = ::waitpid(-1, &status, WNOHANG);
    if (p > 0) {
      const auto it = std::find(workers.begin(), workers.end(), p);
      if (it == workers.end()) continue;  // not one of ours
      const int slot = static_cast<int>(it - workers.begin());
      *it = 0;
      const bool sent_term = s.status != PoolStatus::completed && WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM;
      const std::int64_t running = counters->running[slot].exchange(-1);
      // A worker killed by a signal inside a task (a plugin's segfault, an abort): that task is
      // the casualty, reported once, and a new worker takes the slot while tasks remain.
      if (WIFSIGNALED(status) && !sent_term && running >= 0 && opt.on_crash && s.status == PoolStatus::completed &&
          opt.on_crash(running, WTERMSIG(status))) {
        ++s.crashed_tasks;
        counters->finished.fetch_add(1);
        if (counters->next.load() < tasks && !(opt.stop_requested && opt.stop_requested())) start(slot);
        continue;
      }
      if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0) && !sent_term) {
        ++s.failed_workers;
        if (s.status == PoolStatus::completed) {
          s.status = PoolStatus::worker_failed;
          s.message = WIFSIGNALED(status)
                          ? std::string("a worker died of signal ") + std::to_string(WTERMSIG(status))
                          : "a worker exited with status " + std::to_string(WEXITSTATUS(status)) +
                                (WEXITSTATUS(status) == 4 ? " (its trial's record could not be written)" : "");
        }
      }
      continue;
    }
    if (std::all_of(workers.begin(), workers.end(), [](pid_t w) { return w == 0; })) break;
    if (p < 0 && errno == ECHILD) break;  // nobody left to wait for
    if (s.status == PoolStatus::completed && opt.stop_requested && opt.stop_requested()) {
      s.status = PoolStatus::stopped;
      s.message = "stop requested";
      for (pid_t w : workers)
        if (w > 0) ::kill(w, SIGTERM);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto now = std::chrono::steady_clock::now();
    if (opt.progress && std::chrono::duration<double>(now - last_report).count() >= opt.progress_period_s) {
      last_report = now;
      opt.progress(counters->finished.load(), std::chrono::duration<double>(now - t0).count());
    }
  }
  s.finished = counters->finished.load();
  ::munmap(shared, sizeof(Shared));
  return s;
}

}  // namespace conisim
