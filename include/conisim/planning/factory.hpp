#pragma once
// Planners by name from configuration (the `planner` section, configs/planners.yaml).
#include <memory>
#include <span>

#include "conisim/config/fields.hpp"
#include "conisim/planning/coni_oa.hpp"
#include "conisim/planning/planner.hpp"

namespace conisim {

/// coni_oa: the paper's planner. foa_pointmass: the same modulated field integrated as a point
/// mass (Eq. 4) with a level attitude, i.e. without the dynamics-aware orientation of Eq. 15 (an
/// ablation). none: the reference is the task goal itself, no avoidance.
enum class PlannerType { coni_oa, foa_pointmass, none };
inline constexpr EnumLabel<PlannerType> kPlannerTypeLabels[] = {
    {PlannerType::coni_oa, "coni_oa"}, {PlannerType::foa_pointmass, "foa_pointmass"}, {PlannerType::none, "none"}};
inline std::span<const EnumLabel<PlannerType>> enum_labels(PlannerType) { return kPlannerTypeLabels; }

struct PlannerConfig {
  PlannerType type = PlannerType::coni_oa;
  ConiOaParams coni_oa;  // also used by foa_pointmass; horizon and dt also by none

  template <class A> void visit(A& a) {
    a("type", type, "", Check::any());
    a("coni_oa", coni_oa);
  }
};

std::unique_ptr<LocalPlanner> make_planner(const PlannerConfig& config);

}  // namespace conisim
