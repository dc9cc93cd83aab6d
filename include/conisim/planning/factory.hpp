#pragma once
// Planners by name from configuration (the `planner` section, configs/planners.yaml).
#include <memory>
#include <string>
#include <span>

#include "conisim/core/fields.hpp"
#include "conisim/planning/coni_oa.hpp"
#include "conisim/planning/ego_planner.hpp"
#include "conisim/planning/grid_map.hpp"
#include "conisim/planning/planner.hpp"
#include "conisim/planning/reference.hpp"
#include "conisim/planning/velocity_obstacles.hpp"

namespace conisim {

/// coni_oa: the paper's planner. foa_pointmass: the same modulated field integrated as a point
/// mass (Eq. 4) with a level attitude, i.e. without the dynamics-aware orientation of Eq. 15 (an
/// ablation). none: the reference is the task goal itself, no avoidance. ego_planner, vo, avo:
/// the paper's baselines (docs/baselines.md), planning in N as if it were inertial.
/// coni_oa_dynamic: beyond the paper, CoNi-OA modulating the velocity relative to the obstacles,
/// whose motion in N follows from the UGV's odometry (docs/coni_oa_dynamic.md).
/// python: a function written in Python (planner.python; docs/python.md), made by the Python bridge
/// the program installs (set_external_planner_factory).
enum class PlannerType { coni_oa, foa_pointmass, none, ego_planner, vo, avo, coni_oa_dynamic, python };
inline constexpr EnumLabel<PlannerType> kPlannerTypeLabels[] = {{PlannerType::coni_oa, "coni_oa"},
                                                                {PlannerType::foa_pointmass, "foa_pointmass"},
                                                                {PlannerType::none, "none"},
                                                                {PlannerType::ego_planner, "ego_planner"},
                                                                {PlannerType::vo, "vo"},
                                                                {PlannerType::avo, "avo"},
                                                                {PlannerType::coni_oa_dynamic, "coni_oa_dynamic"},
                                                                {PlannerType::python, "python"}};
inline std::span<const EnumLabel<PlannerType>> enum_labels(PlannerType) { return kPlannerTypeLabels; }

/// planner.type python: `module.callable(observation) -> reference`, called at the planner's rate
/// with numpy arrays (docs/python.md). Its reference grid is planner.reference's.
struct PythonPlannerParams {
  std::string module;             // imported once per process (e.g. "foa_numpy" for examples/foa_numpy.py)
  std::string callable = "plan";  // the function (or callable object) in it
  std::string path;  // directories put first on sys.path, ':'-separated (relative: to the working directory)

  template <class A> void visit(A& a) {
    a("module", module, "", Check::any());
    a("callable", callable, "", Check::any());
    a("path", path, "", Check::any());
  }
};

struct PlannerConfig {
  PlannerType type = PlannerType::coni_oa;
  ConiOaParams coni_oa;                // also used by foa_pointmass and coni_oa_dynamic; horizon and dt also by none
  DynamicFieldParams coni_oa_dynamic;  // coni_oa_dynamic's own options
  ReferenceParams reference;           // the baselines' output grid and flatness step
  GridMapParams grid_map;              // the baselines' local grid map
  EgoPlannerParams ego_planner;
  VoParams vo;
  AvoParams avo;
  PythonPlannerParams python;

  template <class A> void visit(A& a) {
    a("type", type, "", Check::any());
    a("coni_oa", coni_oa);
    a("coni_oa_dynamic", coni_oa_dynamic);
    a("reference", reference);
    a("grid_map", grid_map);
    a("ego_planner", ego_planner);
    a("vo", vo);
    a("avo", avo);
    a("python", python);
  }
  void validate() const;
  /// Whether the planner type is one of the baselines (which use `reference`).
  bool baseline() const {
    return type == PlannerType::ego_planner || type == PlannerType::vo || type == PlannerType::avo;
  }
  /// Whether the planner returns points on planner.reference's grid (the baselines and python).
  bool reference_grid() const { return baseline() || type == PlannerType::python; }
  /// The points the planner returns: (horizon, dt, theta_low) of coni_oa or of reference.
  ReferenceParams output() const {
    return reference_grid() ? reference : ReferenceParams{coni_oa.horizon, coni_oa.dt_s, coni_oa.theta_low_deg};
  }
};

/// Throws ConfigError-like InputError for planner.type python when no factory is installed.
std::unique_ptr<LocalPlanner> make_planner(const PlannerConfig& config);

/// Planners that live above the UAV side (python: they need an interpreter) are made by a factory
/// the program installs once at start-up: the conisim executable and the Python module install
/// the Python bridge's (src/pybridge). Without one, make_planner refuses the type with a message.
using ExternalPlannerFactory = std::unique_ptr<LocalPlanner> (*)(const PlannerConfig& config);
void set_external_planner_factory(PlannerType type, ExternalPlannerFactory factory);

}  // namespace conisim
