#include "conisim/campaign/worker_pool.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace conisim {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("conisim_pool_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// A task far longer than any test: only a stop or a kill ends it.
bool sleep_30_s(std::int64_t) {
  std::this_thread::sleep_for(std::chrono::seconds(30));
  return true;
}

// Every task runs once, in some worker; the workers are other processes (they talk through files).
TEST(CampaignWorkerPool, EveryTaskRunsExactlyOnceInAWorkerProcess) {
  const fs::path dir = scratch("once");
  const pid_t parent = ::getpid();
  WorkerPoolOptions o;
  o.jobs = 3;
  const WorkerPoolSummary s = run_worker_pool(
      10,
      [&](std::int64_t i) {
        std::ofstream(dir / std::to_string(i)) << (::getpid() != parent ? "child" : "parent");
        return true;
      },
      o);
  EXPECT_EQ(s.finished, 10);
  EXPECT_EQ(s.status, PoolStatus::completed);
  EXPECT_EQ(s.failed_workers, 0);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.insert(e.path().filename().string());
    std::ifstream in(e.path());
    std::string who;
    in >> who;
    EXPECT_EQ(who, "child") << e.path();
  }
  EXPECT_EQ(names.size(), 10u);
  fs::remove_all(dir);
}

TEST(CampaignWorkerPool, AStopRequestEndsTheWorkersAndNoTasksIsNoWorker) {
  WorkerPoolOptions o;
  o.jobs = 2;
  o.stop_requested = [] { return true; };
  const auto t0 = std::chrono::steady_clock::now();
  const WorkerPoolSummary s = run_worker_pool(4, sleep_30_s, o);
  EXPECT_EQ(s.status, PoolStatus::stopped);
  EXPECT_EQ(s.failed_workers, 0);  // the stop's SIGTERM is no failure
  EXPECT_EQ(s.finished, 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));  // SIGTERM, not the tasks' end
  EXPECT_EQ(run_worker_pool(0, [](std::int64_t) { return true; }, {}).finished, 0);
}

// A fork that fails after the first worker started: the started worker is stopped and waited
// for, and the pool says why instead of throwing past a running child.
TEST(CampaignWorkerPool, AFailedForkStopsTheStartedWorkersAndSaysWhy) {
  WorkerPoolOptions o;
  o.jobs = 3;
  int forks = 0;
  o.fork_process = [&forks]() -> pid_t {
    if (++forks == 2) {
      errno = EAGAIN;
      return -1;
    }
    return ::fork();
  };
  const auto t0 = std::chrono::steady_clock::now();
  const WorkerPoolSummary s = run_worker_pool(6, sleep_30_s, o);
  EXPECT_EQ(s.status, PoolStatus::fork_failed);
  EXPECT_NE(s.message.find("fork"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find(std::strerror(EAGAIN)), std::string::npos) << s.message;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  int status = 0;
  EXPECT_EQ(::waitpid(-1, &status, WNOHANG), -1);  // no child left behind
  EXPECT_EQ(errno, ECHILD);
}

// A task that reports failure (its record could not be written) and a worker that dies of a
// signal are told apart from a clean end.
TEST(CampaignWorkerPool, AWorkerThatFailsOrDiesIsCounted) {
  WorkerPoolOptions o;
  o.jobs = 2;
  const WorkerPoolSummary failed = run_worker_pool(
      4, [](std::int64_t i) { return i != 1; }, o);
  EXPECT_EQ(failed.status, PoolStatus::worker_failed);
  EXPECT_EQ(failed.failed_workers, 1);
  EXPECT_NE(failed.message.find("could not be written"), std::string::npos) << failed.message;
  const WorkerPoolSummary died = run_worker_pool(
      2,
      [](std::int64_t i) {
        if (i == 0) std::abort();
        return true;
      },
      o);
  EXPECT_EQ(died.status, PoolStatus::worker_failed);
  EXPECT_NE(died.message.find("signal " + std::to_string(SIGABRT)), std::string::npos) << died.message;
}

// Workers die with their parent however it dies (here SIGKILL, which no handler sees): the
// parent is a forked process running the pool; its workers write their PIDs, and once it is
// killed none of them may still be alive.
TEST(CampaignWorkerPool, WorkersDieWithTheirParent) {
  const fs::path dir = scratch("orphans");
  const pid_t pool_parent = ::fork();
  if (pool_parent == 0) {
    WorkerPoolOptions o;
    o.jobs = 2;
    run_worker_pool(
        2,
        [&](std::int64_t i) {
          std::ofstream(dir / ("worker_" + std::to_string(i))) << ::getpid();
          std::this_thread::sleep_for(std::chrono::seconds(60));
          return true;
        },
        o);
    _exit(0);
  }
  std::vector<pid_t> workers;
  const auto t0 = std::chrono::steady_clock::now();
  while (workers.size() < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
    workers.clear();
    for (int i = 0; i < 2; ++i) {
      std::ifstream in(dir / ("worker_" + std::to_string(i)));
      pid_t p = 0;
      if (in >> p) workers.push_back(p);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(workers.size(), 2u);
  ::kill(pool_parent, SIGKILL);
  ::waitpid(pool_parent, nullptr, 0);
  for (pid_t w : workers) {
    const auto t1 = std::chrono::steady_clock::now();
    // A dead worker is a zombie of init (or gone): kill(pid, 0) fails once it is reaped; allow
    // the reaper a moment, and accept a zombie (state Z) as dead.
    bool alive = true;
    while (alive && std::chrono::steady_clock::now() - t1 < std::chrono::seconds(5)) {
      std::ifstream stat("/proc/" + std::to_string(w) + "/stat");
      std::string pid, comm, state;
      alive = static_cast<bool>(stat >> pid >> comm >> state) && state != "Z" && state != "X";
      if (alive) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_FALSE(alive) << "worker " << w << " outlived its parent";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace conisim
