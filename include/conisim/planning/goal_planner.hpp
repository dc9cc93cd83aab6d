#pragma once
// The `none` planner, no avoidance: the task's own trajectory as it is (the reference the other
// planners are measured against).
#include "conisim/planning/planner.hpp"
#include "conisim/planning/reference.hpp"

namespace conisim {

/// The task's own trajectory (PlannerInput::task_N), which the stack samples on the controller's
/// horizon; without one (`conisim plan`), every point of planner.reference's grid is the goal at
/// rest, level, with the hover input.
class GoalPlanner final : public LocalPlanner {
 public:
  explicit GoalPlanner(const ReferenceParams& grid) : horizon_(grid.horizon), dt_(grid.dt_s) {}
  const char* name() const override { return "none"; }
  PlanSummary plan(const PlannerInput& in, ReferenceTrajectory* out) override;

 private:
  int horizon_;
  double dt_;
};

}  // namespace conisim
