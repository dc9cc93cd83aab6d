#pragma once
// CoNi-MPC as a UavController, with its fallback chain, and the controller factory.
#include <memory>

#include "conisim/mpc/controller_config.hpp"
#include "conisim/control/controller.hpp"
#include "conisim/mpc/nmpc.hpp"

namespace conisim {

/// Counts over a controller's life (every solve has exactly one status).
struct MpcCounters {
  std::int64_t solves = 0;
  std::int64_t by_status[std::size(kNmpcStatusLabels)] = {};
  std::int64_t fallback_shifted = 0;  // failed solves answered by the previous solution, shifted
  std::int64_t fallback_hover = 0;    // failed solves answered by hover
};

/// Each tick: solve from the observation (x_hat, n_hat) for the reference; apply u_0 when the
/// solve is usable, else the previous solution at the elapsed time (while it covers it), else
/// hover [g, 0, 0, 0]. Commands are clamped to the input bounds whatever happens.
class MpcController final : public UavController {
 public:
  MpcController(const NmpcParams& params, double gravity_mps2);
  const char* name() const override { return "mpc"; }
  ControlStatus compute(const Observation& obs, const ReferenceTrajectory& ref, double budget_s,
                        ControlInput* u) override;
  const ControlReport& report() const override { return report_; }
  bool tracks_reference() const override { return true; }
  const MpcCounters& counters() const { return counters_; }
  const NmpcSummary& last_summary() const { return solver_.last_summary(); }
  const NmpcSolver& solver() const { return solver_; }

 private:
  NmpcParams params_;
  double gravity_;
  NmpcSolver solver_;
  ControlReport report_;
  MpcCounters counters_;
};

std::unique_ptr<UavController> make_controller(const ControllerConfig& config, double gravity_mps2);

}  // namespace conisim
