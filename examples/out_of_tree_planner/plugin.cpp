// The library's manifest: one planner and one controller, checked against the conisim version
// this library is compiled against when conisim loads it.
#include <conisim/control/plugin_api.hpp>
#include <conisim/planning/plugin_api.hpp>

#include "apf_planner.hpp"
#include "pd_controller.hpp"

CONISIM_EXPORT_PLANNER_PLUGINS(conisim::planner_plugin<apf::ApfPlanner, apf::ApfParams>(
    "apf", "artificial potential field on the LiDAR points in N (Khatib 1986)"))
CONISIM_EXPORT_CONTROLLER_PLUGINS(conisim::controller_plugin<apf::PdController, apf::PdParams>(
    "pd_attitude", "cascaded PD position and attitude control in N"))
