#include "conisim/campaign/worker_pool.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

namespace conisim {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("conisim_pool_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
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
  EXPECT_FALSE(s.stopped);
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
  const WorkerPoolSummary s = run_worker_pool(
      4,
      [](std::int64_t) {
        std::this_thread::sleep_for(std::chrono::seconds(30));
        return true;
      },
      o);
  EXPECT_TRUE(s.stopped);
  EXPECT_EQ(s.finished, 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));  // SIGTERM, not the tasks' end
  EXPECT_EQ(run_worker_pool(0, [](std::int64_t) { return true; }, {}).finished, 0);
}

}  // namespace
}  // namespace conisim
