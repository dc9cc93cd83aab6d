#include "conisim/mpc/mpc_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "conisim/core/foreign_code.hpp"

namespace conisim {

MpcController::MpcController(const NmpcParams& params, double gravity_mps2)
    : params_(params), gravity_(gravity_mps2), solver_(params, gravity_mps2) {}

ControlStatus MpcController::compute(const Observation& obs, const ReferenceTrajectory& ref, double budget_s,
                                     ControlInput* u) {
  const auto t0 = std::chrono::steady_clock::now();
  StateVec<double> x0;
  x0 << obs.x_hat.p_NB_N, obs.x_hat.v_NB_N, to_wxyz(obs.x_hat.q_NB);
  const NmpcSummary& summary = solver_.solve(obs.t_s, x0, obs.n_hat, ref, budget_s > 0.0 ? budget_s : 1e6);
  ++counters_.solves;
  ++counters_.by_status[static_cast<int>(summary.status)];
  InputVec<double> cmd(gravity_, 0.0, 0.0, 0.0);
  ControlStatus status = ControlStatus::ok;
  if (summary.usable()) {
    cmd = solver_.inputs().front();
  } else {
    status = ControlStatus::fallback;
    // The previous usable solution at the elapsed time, while its horizon covers it.
    const double age = obs.t_s - solver_.solution_time();
    const int k = std::isfinite(age) && age >= 0.0 ? static_cast<int>(std::floor(age / params_.dt_s + 1e-9)) : -1;
    if (k >= 0 && k < params_.horizon) {
      cmd = solver_.inputs()[static_cast<std::size_t>(k)];
      ++counters_.fallback_shifted;
    } else {
      ++counters_.fallback_hover;
    }
  }
  u->thrust_mps2 = std::clamp(cmd[0], params_.thrust_min_mps2, params_.thrust_max_mps2);
  u->omega_B = Eigen::Vector3d(std::clamp(cmd[1], -params_.rate_rp_max_radps, params_.rate_rp_max_radps),
                               std::clamp(cmd[2], -params_.rate_rp_max_radps, params_.rate_rp_max_radps),
                               std::clamp(cmd[3], -params_.rate_yaw_max_radps, params_.rate_yaw_max_radps));
  // Saturation: 1 % of each bound's range (docs/campaign.md, "Failure causes").
  const auto at_bound = [](double v, double lo, double hi) {
    const double tol = 0.01 * (hi - lo);
    return v <= lo + tol || v >= hi - tol;
  };
  const double rp = params_.rate_rp_max_radps, yaw = params_.rate_yaw_max_radps;
  report_.saturated_inputs = at_bound(u->thrust_mps2, params_.thrust_min_mps2, params_.thrust_max_mps2) +
                             at_bound(u->omega_B.x(), -rp, rp) + at_bound(u->omega_B.y(), -rp, rp) +
                             at_bound(u->omega_B.z(), -yaw, yaw);
  report_.status = status;
  report_.solver_status = static_cast<int>(summary.status);
  report_.iterations = summary.iterations;
  report_.message = summary.message;
  report_.compute_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return status;
}

namespace {

/// uav_controller.type plugin: the library's controller behind a guard. What a foreign
/// controller may do wrong (throw, return non-finite numbers) becomes the tick's `failed` status
/// with hover sent, counted like any controller failure; the report is the guard's own.
class GuardedController final : public UavController {
 public:
  GuardedController(std::unique_ptr<UavController> inner, std::string name, const std::string& library,
                    double gravity_mps2)
      : inner_(std::move(inner)),
        name_(std::move(name)),
        what_("plugin controller '" + name_ + "' (" + library + ")"),
        gravity_(gravity_mps2),
        tracks_(inner_->tracks_reference()) {}
  const char* name() const override { return name_.c_str(); }
  bool tracks_reference() const override { return tracks_; }
  const ControlReport& report() const override { return report_; }
  ControlStatus compute(const Observation& obs, const ReferenceTrajectory& ref, double budget_s,
                        ControlInput* u) override {
    const auto t0 = std::chrono::steady_clock::now();
    ControlStatus status = ControlStatus::failed;
    std::string why;
    try {
      const ForeignCodeScope running(what_.c_str());
      status = inner_->compute(obs, ref, budget_s, u);
      report_ = inner_->report();
      if (!std::isfinite(u->thrust_mps2) || !u->omega_B.allFinite())
        status = ControlStatus::failed, why = "plugin controller " + name_ + " returned a non-finite command";
    } catch (const std::exception& e) {
      why = "plugin controller " + name_ + " threw: " + e.what();
    } catch (...) {
      why = "plugin controller " + name_ + " threw a non-standard exception";
    }
    if (!why.empty()) {
      u->thrust_mps2 = gravity_;
      u->omega_B.setZero();
      report_ = {};
      report_.message = why;
    }
    report_.status = status;
    report_.compute_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return status;
  }

 private:
  std::unique_ptr<UavController> inner_;
  std::string name_;
  std::string what_;  // for the fatal-signal report
  double gravity_;
  bool tracks_;
  ControlReport report_;
};

std::unique_ptr<UavController> make_plugin_controller(const ControllerConfig& config, double gravity_mps2) {
  ControllerPluginParams p = config.plugin;
  const ControllerPlugin& entry = p.resolved_entry();
  std::unique_ptr<UavController> inner;
  try {
    inner = entry.make(p.params, gravity_mps2);
  } catch (const std::exception& e) {
    throw InputError("plugin controller " + p.name + " (" + p.library + "): its constructor threw: " + e.what());
  }
  if (!inner) throw InputError("plugin controller " + p.name + " (" + p.library + ") made no controller");
  return std::make_unique<GuardedController>(std::move(inner), p.name, p.library, gravity_mps2);
}

}  // namespace

std::unique_ptr<UavController> make_controller(const ControllerConfig& config, double gravity_mps2) {
  switch (config.type) {
    case ControllerType::open_loop:
      return std::make_unique<OpenLoopController>(config.open_loop);
    case ControllerType::mpc:
      return std::make_unique<MpcController>(config.mpc, gravity_mps2);
    case ControllerType::plugin:
      return make_plugin_controller(config, gravity_mps2);
  }
  return nullptr;
}

}  // namespace conisim
