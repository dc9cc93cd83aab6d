#include "conisim/planning/goal_planner.hpp"

#include "conisim/planning/factory.hpp"

namespace conisim {

PlanSummary GoalPlanner::plan(const PlannerInput& in, ReferenceTrajectory* out) {
  if (!in.task_N.empty()) {  // the task's own trajectory, as the stack computed it
    out->dt_s = in.task_dt_s;
    out->points.assign(in.task_N.begin(), in.task_N.end());
    return {};
  }
  out->dt_s = dt_;
  out->points.resize(static_cast<std::size_t>(horizon_));
  if (!in.goal_N.allFinite()) return {PlanStatus::invalid_input, "non-finite goal"};
  for (int i = 0; i < horizon_; ++i) {
    ReferencePoint& rp = out->points[static_cast<std::size_t>(i)];
    rp.t_s = (i + 1) * dt_;
    rp.p_NB_N = in.goal_N;
    rp.v_NB_N.setZero();
    rp.q_NB = Eigen::Quaterniond::Identity();
    rp.u = Eigen::Vector4d(in.gravity_mps2, 0.0, 0.0, 0.0);
  }
  return {PlanStatus::unmodulated, "none: the goal itself, no avoidance"};
}

CONISIM_REGISTER_PLANNERS(none) {
  r.section<ReferenceParams>("reference");
  PlannerEntry e;
  e.name = "none";
  e.summary = "the task's own trajectory, no avoidance";
  e.traits.task_passthrough = true;
  e.sections = {"reference"};
  e.make = [](const PlannerConfig& c) -> std::unique_ptr<LocalPlanner> {
    return std::make_unique<GoalPlanner>(c.params<ReferenceParams>("reference"));
  };
  r.add(std::move(e));
}

}  // namespace conisim
