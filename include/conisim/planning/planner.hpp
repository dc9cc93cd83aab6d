#pragma once
// Local planners: one interface for CoNi-OA and the baselines. A planner gets the observation
// (relative quantities only), the task goal in N and a time budget, and returns a reference
// trajectory of states (p, v, q) and inputs at a fixed dt for the NMPC. It never owns the clock
// or the world.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

#include "conisim/core/fields.hpp"
#include "conisim/msgs/observation.hpp"
#include "conisim/msgs/reference.hpp"

namespace conisim {

/// ok: a plan; unmodulated: nothing to avoid, the goal-directed motion; invalid_input: non-finite
/// state or goal; emergency_stop: no collision-free plan and a collision ahead, so the reference
/// holds the UAV where it is (Ego-Planner's emergency stop).
/// failed: the planner raised or returned an unusable plan (planner.type python: wrong shapes,
/// non-finite values); the reference is then the task's own.
enum class PlanStatus { ok, unmodulated, invalid_input, emergency_stop, failed };
inline constexpr EnumLabel<PlanStatus> kPlanStatusLabels[] = {{PlanStatus::ok, "ok"},
                                                              {PlanStatus::unmodulated, "unmodulated"},
                                                              {PlanStatus::invalid_input, "invalid_input"},
                                                              {PlanStatus::emergency_stop, "emergency_stop"},
                                                              {PlanStatus::failed, "failed"}};
inline std::span<const EnumLabel<PlanStatus>> enum_labels(PlanStatus) { return kPlanStatusLabels; }

struct PlanSummary {
  PlanStatus status = PlanStatus::ok;
  std::string message;
};

struct PlannerInput {
  const Observation* observation = nullptr;
  Eigen::Vector3d goal_N = Eigen::Vector3d::Zero();    // task goal in N, now (m)
  Eigen::Vector3d goal_v_N = Eigen::Vector3d::Zero();  // its velocity in N, now (m/s)
  // The task's own trajectory (the paper's "pre-computed task trajectory", Fig. 1) at the plan's
  // times t + (i + 1) dt; empty: the goal holds still.
  std::span<const ReferencePoint> task_N;
  double task_dt_s = 0.1;      // spacing of task_N (s)
  double gravity_mps2 = 9.81;  // for the hover reference input
  double budget_s = 0.01;      // compute budget (s)
};

class LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;
  virtual const char* name() const = 0;
  /// Fills `out` (its storage is reused between calls); numerical trouble is a status, not a throw.
  virtual PlanSummary plan(const PlannerInput& in, ReferenceTrajectory* out) = 0;
};

}  // namespace conisim
