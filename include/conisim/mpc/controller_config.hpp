#pragma once
// The `uav_controller` section: which controller the UAV stack runs (make_controller).
#include <span>

#include "conisim/core/fields.hpp"
#include "conisim/control/command_schedule.hpp"
#include "conisim/control/plugin_api.hpp"
#include "conisim/mpc/nmpc.hpp"

namespace conisim {

/// The UAV stack's controller: open_loop replays a command table (dynamics checks); mpc is
/// CoNi-MPC (configs/mpc.yaml, docs/mpc.md); plugin a controller from a shared library
/// (uav_controller.plugin; control/plugin_api.hpp, docs/extending.md).
enum class ControllerType { open_loop, mpc, plugin };
inline constexpr EnumLabel<ControllerType> kControllerTypeLabels[] = {
    {ControllerType::open_loop, "open_loop"}, {ControllerType::mpc, "mpc"}, {ControllerType::plugin, "plugin"}};
inline std::span<const EnumLabel<ControllerType>> enum_labels(ControllerType) { return kControllerTypeLabels; }

struct ControllerConfig {
  ControllerType type = ControllerType::open_loop;
  CommandSchedule open_loop{Interpolation::hold,
                            {{0.0, 9.81, 0.0, 0.0, 0.0}}};  // rows [t (s), T (m/s^2), Omega_B (rad/s)]; default hover
  double budget_s = 0.0;  // wall-time budget per control tick (s); 0 = none, so results never depend on the machine
  NmpcParams mpc;
  ControllerPluginParams plugin;

  template <class A> void visit(A& a) {
    a("type", type, "", Check::any());
    a("open_loop", open_loop);
    a("budget_s", budget_s, "s", Check::non_negative());
    a("mpc", mpc);
    a("plugin", plugin);
  }
};

}  // namespace conisim
