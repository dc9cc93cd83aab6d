#include "conisim/mpc/mpc_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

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

std::unique_ptr<UavController> make_controller(const ControllerConfig& config, double gravity_mps2) {
  switch (config.type) {
    case ControllerType::open_loop:
      return std::make_unique<OpenLoopController>(config.open_loop);
    case ControllerType::mpc:
      return std::make_unique<MpcController>(config.mpc, gravity_mps2);
  }
  return nullptr;
}

}  // namespace conisim
