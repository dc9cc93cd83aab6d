#pragma once
// Naming the foreign code (a plugin's planner or controller, a Python function) that was running
// when the process died of a fatal signal: conisim cannot survive a segfault in code it did not
// write, but it can say whose it was before it dies (docs/extending.md, "When a plugin crashes").
namespace conisim {

/// While alive, `what` ("plugin planner 'apf' (libapf.so)") is what the fatal-signal report
/// names. Scopes nest; `what` must outlive the scope. Two stores: cheap enough for every call.
class ForeignCodeScope {
 public:
  explicit ForeignCodeScope(const char* what);
  ~ForeignCodeScope();
  ForeignCodeScope(const ForeignCodeScope&) = delete;
  ForeignCodeScope& operator=(const ForeignCodeScope&) = delete;

 private:
  const char* previous_;
};

/// Installs handlers for SIGSEGV, SIGBUS, SIGFPE, SIGILL and SIGABRT that write one line to
/// stderr ("conisim: fatal signal 11 (SIGSEGV) while running plugin planner 'apf' (...)", or "in
/// conisim itself") and then die of the same signal with its default action, so exit statuses
/// and core dumps are what they would have been. The conisim executable installs them at start.
void install_fatal_signal_report();

}  // namespace conisim
