#pragma once
// UAV controllers: one interface, created by name from config (make_controller, in the mpc
// component). A controller is given the observation and the reference; it never owns the clock
// or the world.
#include <memory>
#include <span>
#include <string>

#include "conisim/core/fields.hpp"
#include "conisim/control/command_schedule.hpp"
#include "conisim/msgs/observation.hpp"
#include "conisim/msgs/reference.hpp"

namespace conisim {

/// ok: the controller's own answer. fallback: a substitute command (e.g. the NMPC failed and the
/// shifted previous solution or hover was sent). failed: no command could be formed.
enum class ControlStatus { ok, fallback, failed };
inline constexpr EnumLabel<ControlStatus> kControlStatusLabels[] = {
    {ControlStatus::ok, "ok"}, {ControlStatus::fallback, "fallback"}, {ControlStatus::failed, "failed"}};
inline std::span<const EnumLabel<ControlStatus>> enum_labels(ControlStatus) { return kControlStatusLabels; }

/// What the latest compute() did, for logs and metrics.
struct ControlReport {
  ControlStatus status = ControlStatus::ok;
  int solver_status = 0;        // the controller's own status enum (NmpcStatus for mpc), as an integer
  int iterations = 0;           // solver iterations (0 when there is no solver)
  double compute_time_s = 0.0;  // wall time of compute() (s)
  /// Applied input components [T, Omega_x, Omega_y, Omega_z] at a bound: within 1 % of the
  /// bound's range from it (an interior-point solver never reaches a bound exactly).
  int saturated_inputs = 0;
  std::string message;
};

class UavController {
 public:
  virtual ~UavController() = default;
  virtual const char* name() const = 0;
  /// Writes the command for this tick. `ref` is the reference in N (points at ref.dt_s after
  /// obs.t_s); `budget_s` the wall-time budget (0: none). Never throws for numerical trouble.
  virtual ControlStatus compute(const Observation& obs, const ReferenceTrajectory& ref, double budget_s,
                                ControlInput* u) = 0;
  virtual const ControlReport& report() const = 0;
  /// Whether compute() uses the reference: the stack plans only for a controller that does.
  virtual bool tracks_reference() const = 0;
};

/// Replays [T, Omega_B] from a command table, ignoring observation and reference. Used to
/// validate dynamics.
class OpenLoopController final : public UavController {
 public:
  explicit OpenLoopController(const CommandSchedule& schedule) : schedule_(schedule) {}
  const char* name() const override { return "open_loop"; }
  ControlStatus compute(const Observation& obs, const ReferenceTrajectory& ref, double budget_s,
                        ControlInput* u) override;
  const ControlReport& report() const override { return report_; }
  bool tracks_reference() const override { return false; }

 private:
  CommandSchedule schedule_;
  ControlReport report_;
};

}  // namespace conisim
