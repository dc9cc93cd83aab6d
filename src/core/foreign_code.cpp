#include "conisim/core/foreign_code.hpp"

#include <signal.h>
#include <string.h>
#include <unistd.h>

#include <atomic>

namespace conisim {
namespace {

// Process-wide on purpose: a signal handler can read nothing else. Diagnostics only.
std::atomic<const char*> g_running{nullptr};

void write_all(const char* s) {
  std::size_t n = ::strlen(s);
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w, n -= static_cast<std::size_t>(w);
  }
}

void report(int sig) {
  // Only async-signal-safe calls: write(2) and formatting by hand.
  char num[16];
  int k = 0;
  for (int v = sig; k == 0 || v > 0; v /= 10) num[k++] = static_cast<char>('0' + v % 10);
  char digits[16];
  for (int i = 0; i < k; ++i) digits[i] = num[k - 1 - i];
  digits[k] = '\0';
  write_all("conisim: fatal signal ");
  write_all(digits);
  if (const char* name = ::sigabbrev_np(sig)) {
    write_all(" (SIG");
    write_all(name);
    write_all(")");
  }
  const char* what = g_running.load();
  write_all(what ? " while running " : " in conisim itself");
  if (what) write_all(what);
  write_all("\n");
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

ForeignCodeScope::ForeignCodeScope(const char* what) : previous_(g_running.exchange(what)) {}
ForeignCodeScope::~ForeignCodeScope() { g_running.store(previous_); }

void install_fatal_signal_report() {
  struct sigaction sa {};
  sa.sa_handler = &report;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_NODEFER;
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::sigaction(sig, &sa, nullptr);
}

}  // namespace conisim
