// A plugin that misbehaves on request, for tests/plugin/plugin_test.cpp: a planner and a
// controller that behave (hold the task's point, hover) for `good_calls` calls and then throw,
// return NaN, return nothing, sleep past any budget, or crash the process.
#include <conisim/control/plugin_api.hpp>
#include <conisim/planning/plugin_api.hpp>

#include <chrono>
#include <csignal>
#include <limits>
#include <stdexcept>
#include <thread>

namespace misbehave {

enum class Mode { ok, raise, nan, empty, slow, crash };
inline constexpr conisim::EnumLabel<Mode> kModeLabels[] = {{Mode::ok, "ok"},     {Mode::raise, "raise"},
                                                           {Mode::nan, "nan"},   {Mode::empty, "empty"},
                                                           {Mode::slow, "slow"}, {Mode::crash, "crash"}};
inline std::span<const conisim::EnumLabel<Mode>> enum_labels(Mode) { return kModeLabels; }

struct Params {
  Mode mode = Mode::ok;
  int good_calls = 0;  // calls that behave before the mode takes over
  template <class A> void visit(A& a) {
    a("mode", mode, "", conisim::Check::any());
    a("good_calls", good_calls, "", conisim::Check::non_negative());
  }
};

[[noreturn]] void crash() {
  std::raise(SIGSEGV);  // what a stray pointer does, without the undefined behaviour
  std::abort();
}

class Planner final : public conisim::LocalPlanner {
 public:
  Planner(const Params& p, const conisim::ReferenceParams& grid) : p_(p), grid_(grid) {}
  const char* name() const override { return "misbehave"; }
  conisim::PlanSummary plan(const conisim::PlannerInput& in, conisim::ReferenceTrajectory* out) override {
    out->dt_s = grid_.dt_s;
    out->points.assign(static_cast<std::size_t>(grid_.horizon), conisim::ReferencePoint{});
    for (std::size_t i = 0; i < out->points.size(); ++i) {
      auto& rp = out->points[i];
      rp.t_s = static_cast<double>(i + 1) * grid_.dt_s;
      rp.p_NB_N = i < in.task_N.size() ? in.task_N[i].p_NB_N : in.goal_N;
      rp.u = Eigen::Vector4d(in.gravity_mps2, 0.0, 0.0, 0.0);
    }
    if (calls_++ < p_.good_calls) return {};
    switch (p_.mode) {
      case Mode::ok:
        return {};
      case Mode::raise:
        throw std::runtime_error("asked to throw");
      case Mode::nan:
        out->points[3].p_NB_N.x() = std::numeric_limits<double>::quiet_NaN();
        return {};
      case Mode::empty:
        out->points.clear();
        return {};
      case Mode::slow:
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        return {};
      case Mode::crash:
        crash();
    }
    return {};
  }

 private:
  Params p_;
  conisim::ReferenceParams grid_;
  int calls_ = 0;
};

class Controller final : public conisim::UavController {
 public:
  Controller(const Params& p, double g) : p_(p), g_(g) {}
  const char* name() const override { return "misbehave"; }
  const conisim::ControlReport& report() const override { return report_; }
  bool tracks_reference() const override { return true; }
  conisim::ControlStatus compute(const conisim::Observation&, const conisim::ReferenceTrajectory&, double,
                                 conisim::ControlInput* u) override {
    u->thrust_mps2 = g_;
    u->omega_B.setZero();
    if (calls_++ < p_.good_calls) return conisim::ControlStatus::ok;
    switch (p_.mode) {
      case Mode::raise:
        throw std::runtime_error("asked to throw");
      case Mode::nan:
        u->thrust_mps2 = std::numeric_limits<double>::quiet_NaN();
        break;
      case Mode::crash:
        crash();
      default:
        break;
    }
    return conisim::ControlStatus::ok;
  }

 private:
  Params p_;
  double g_;
  int calls_ = 0;
  conisim::ControlReport report_;
};

}  // namespace misbehave

CONISIM_EXPORT_PLANNER_PLUGINS(conisim::planner_plugin<misbehave::Planner, misbehave::Params>("misbehave",
                                                                                              "misbehaves on request"))
CONISIM_EXPORT_CONTROLLER_PLUGINS(
    conisim::controller_plugin<misbehave::Controller, misbehave::Params>("misbehave", "misbehaves on request"))
