#include "conisim/mpc/ipopt_process.hpp"

#include <malloc.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <ctime>
#include <mutex>

namespace conisim::ipopt_process {
namespace {
std::atomic<int> g_fast_scopes{0};
std::atomic<std::int64_t> g_fast_calls{0};
std::once_flag g_malloc_once;
std::atomic<bool> g_keeps{false};
}  // namespace

FastClockScope::FastClockScope() { g_fast_scopes.fetch_add(1, std::memory_order_relaxed); }
FastClockScope::~FastClockScope() { g_fast_scopes.fetch_sub(1, std::memory_order_relaxed); }
bool fast_clock_active() { return g_fast_scopes.load(std::memory_order_relaxed) > 0; }
std::int64_t fast_clock_calls() { return g_fast_calls.load(std::memory_order_relaxed); }

int real_getrusage(int who, struct rusage* usage) { return static_cast<int>(syscall(SYS_getrusage, who, usage)); }

void keep_freed_memory() {
  std::call_once(g_malloc_once, [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    g_keeps.store(true);
  });
}
bool keeps_freed_memory() { return g_keeps.load(); }

}  // namespace conisim::ipopt_process

// The process's getrusage (see the header): it takes precedence over libc's for every caller in
// the process, Ipopt included, because the executable defines it.
extern "C" int getrusage(__rusage_who_t who, struct rusage* usage) noexcept {
  using namespace conisim::ipopt_process;
  if (who == RUSAGE_SELF && usage != nullptr && fast_clock_active()) {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    std::memset(usage, 0, sizeof(*usage));
    usage->ru_utime.tv_sec = ts.tv_sec;
    usage->ru_utime.tv_usec = ts.tv_nsec / 1000;
    g_fast_calls.fetch_add(1, std::memory_order_relaxed);
    return 0;
  }
  return real_getrusage(who, usage);
}
