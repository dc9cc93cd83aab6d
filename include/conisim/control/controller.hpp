#pragma once
// UAV controllers: one interface, created by name from config. A controller is given the
// observation and never owns the clock or the world.
#include <memory>
#include <span>
#include <string>

#include "conisim/config/scenario.hpp"
#include "conisim/control/observation.hpp"

namespace conisim {

enum class ControlStatus { ok, fallback, failed };
inline constexpr EnumLabel<ControlStatus> kControlStatusLabels[] = {
    {ControlStatus::ok, "ok"}, {ControlStatus::fallback, "fallback"}, {ControlStatus::failed, "failed"}};
inline std::span<const EnumLabel<ControlStatus>> enum_labels(ControlStatus) { return kControlStatusLabels; }

class UavController {
 public:
  virtual ~UavController() = default;
  virtual const char* name() const = 0;
  /// Writes the command for this tick; never throws for numerical trouble (it reports a status).
  virtual ControlStatus compute(const Observation& obs, ControlInput* u) = 0;
};

/// Replays [T, Omega_B] from a command table, ignoring the observation. Used to validate dynamics.
class OpenLoopController final : public UavController {
 public:
  explicit OpenLoopController(const CommandSchedule& schedule) : schedule_(schedule) {}
  const char* name() const override { return "open_loop"; }
  ControlStatus compute(const Observation& obs, ControlInput* u) override;

 private:
  CommandSchedule schedule_;
};

std::unique_ptr<UavController> make_controller(const ControllerConfig& config);

}  // namespace conisim
