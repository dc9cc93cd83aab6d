#pragma once
// Two process-wide tunings that make Ipopt 3.11 + MUMPS fast on this problem, each explicit,
// switched by an NmpcParams key, documented in docs/mpc.md and tested in ipopt_process_test.
//
// 1. Ipopt 3.11 times every internal step with getrusage(RUSAGE_SELF) (its CpuTime()), about six
//    system calls per timed step, and no option turns that off before Ipopt 3.13: 25-30 % of a
//    solve on these VMs. conisim defines getrusage itself (this translation unit); while at least
//    one FastClockScope is alive, RUSAGE_SELF answers from CLOCK_MONOTONIC (no system call:
//    the vDSO) in ru_utime, with every other field zero, so Ipopt's "CPU time" (and max_cpu_time)
//    becomes the wall time of the solving thread. Otherwise, and for every other `who`, the call
//    goes straight to the kernel. Code that wants real resource usage calls real_getrusage().
// 2. MUMPS frees and re-allocates its work arrays on every call; glibc returns such blocks to the
//    kernel (munmap or trim) and faults them in again. keep_freed_memory() raises malloc's mmap
//    and trim thresholds (mallopt) so they stay in the heap. Irreversible, idempotent.
#include <sys/resource.h>

#include <cstdint>

namespace conisim::ipopt_process {

/// RAII: the fast clock is on while any scope is alive (reference counted, thread-safe).
class FastClockScope {
 public:
  FastClockScope();
  ~FastClockScope();
  FastClockScope(const FastClockScope&) = delete;
  FastClockScope& operator=(const FastClockScope&) = delete;
};

bool fast_clock_active();
/// getrusage calls answered by the fast clock so far (the test's evidence that Ipopt's calls reach it).
std::int64_t fast_clock_calls();
/// getrusage straight from the kernel, whatever the switch.
int real_getrusage(int who, struct rusage* usage);
/// mallopt(M_MMAP_THRESHOLD, 64 MiB) and mallopt(M_TRIM_THRESHOLD, 512 MiB), once per process.
void keep_freed_memory();
bool keeps_freed_memory();

}  // namespace conisim::ipopt_process
