#include "conisim/mpc/ipopt_process.hpp"

#include <gtest/gtest.h>
#include <malloc.h>
#include <sys/resource.h>

#include <ctime>
#include <vector>

#include "conisim/mpc/nmpc.hpp"

namespace conisim {
namespace {

double monotonic_s() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

TEST(IpoptProcess, FastClockAnswersRusageSelfFromTheMonotonicClockOnlyWhileAScopeLives) {
  rusage r{};
  ASSERT_FALSE(ipopt_process::fast_clock_active());
  ASSERT_EQ(getrusage(RUSAGE_SELF, &r), 0);
  EXPECT_GT(r.ru_maxrss, 0);  // the kernel's answer: real resource usage
  {
    ipopt_process::FastClockScope scope;
    EXPECT_TRUE(ipopt_process::fast_clock_active());
    const std::int64_t calls = ipopt_process::fast_clock_calls();
    ASSERT_EQ(getrusage(RUSAGE_SELF, &r), 0);
    const double t = static_cast<double>(r.ru_utime.tv_sec) + 1e-6 * static_cast<double>(r.ru_utime.tv_usec);
    EXPECT_NEAR(t, monotonic_s(), 1e-3);
    EXPECT_EQ(r.ru_stime.tv_sec, 0);
    EXPECT_EQ(r.ru_maxrss, 0);
    EXPECT_EQ(ipopt_process::fast_clock_calls(), calls + 1);
    // Other `who` values and real_getrusage still reach the kernel.
    rusage k{};
    ASSERT_EQ(ipopt_process::real_getrusage(RUSAGE_SELF, &k), 0);
    EXPECT_GT(k.ru_maxrss, 0);
    ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &k), 0);
    EXPECT_EQ(ipopt_process::fast_clock_calls(), calls + 1);
  }
  EXPECT_FALSE(ipopt_process::fast_clock_active());
  ASSERT_EQ(getrusage(RUSAGE_SELF, &r), 0);
  EXPECT_GT(r.ru_maxrss, 0);
}

TEST(IpoptProcess, IpoptsOwnTimerCallsReachTheFastClock) {
  // Evidence that the interposition works for the shared library: a solve with the switch on
  // makes Ipopt's getrusage calls land here; with it off, none do.
  NmpcParams p;
  p.horizon = 5;
  StateVec<double> x0;
  x0 << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  ReferenceTrajectory ref;
  ref.points.resize(5);
  for (auto& rp : ref.points) rp.p_NB_N = Eigen::Vector3d(0.5, 0.0, 1.0);
  for (bool on : {false, true}) {
    p.fast_ipopt_clock = on;
    NmpcSolver solver(p, 9.81);
    const std::int64_t before = ipopt_process::fast_clock_calls();
    const NmpcSummary s = solver.solve(0.0, x0, inertial_noninertial(9.81), ref, 10.0);
    EXPECT_TRUE(s.usable()) << s.message;
    if (on)
      EXPECT_GT(ipopt_process::fast_clock_calls(), before + 10);
    else
      EXPECT_EQ(ipopt_process::fast_clock_calls(), before);
  }
}

#if defined(__SANITIZE_ADDRESS__)
#define CONISIM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CONISIM_ASAN 1
#endif
#endif

TEST(IpoptProcess, KeepFreedMemoryKeepsALargeFreedBlockInTheHeap) {
#ifdef CONISIM_ASAN
  GTEST_SKIP() << "AddressSanitizer replaces glibc's malloc: mallopt and mallinfo2 describe a heap it does not use";
#endif
  ipopt_process::keep_freed_memory();
  EXPECT_TRUE(ipopt_process::keeps_freed_memory());
  // Below the raised mmap threshold a 16 MiB block comes from the heap (above the default
  // threshold glibc would mmap it), and freeing it does not trim the heap back.
  const struct mallinfo2 before = mallinfo2();
  std::size_t arena_while_held = 0;
  {
    std::vector<char> big(16u << 20, 1);
    const struct mallinfo2 held = mallinfo2();
    EXPECT_EQ(held.hblkhd, before.hblkhd);  // not mmapped
    arena_while_held = held.arena;
    EXPECT_EQ(big[123], 1);
  }
  const struct mallinfo2 after = mallinfo2();
  EXPECT_EQ(after.arena, arena_while_held);  // kept in the heap, not returned to the kernel
  EXPECT_GE(after.fordblks, std::size_t{16u << 20});
}

}  // namespace
}  // namespace conisim
