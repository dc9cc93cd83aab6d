#include "conisim/planning/factory.hpp"

namespace conisim {

void PlannerConfig::validate() const {
  try {
    grid_map.validate();
  } catch (const ValidationError& e) {
    throw ValidationError("grid_map." + e.key, e.what());
  }
}

std::unique_ptr<LocalPlanner> make_planner(const PlannerConfig& config) {
  switch (config.type) {
    case PlannerType::coni_oa:
      return std::make_unique<ConiOaPlanner>(config.coni_oa, true);
    case PlannerType::coni_oa_dynamic:
      return std::make_unique<ConiOaPlanner>(config.coni_oa, true, config.coni_oa_dynamic);
    case PlannerType::foa_pointmass:
      return std::make_unique<ConiOaPlanner>(config.coni_oa, false);
    case PlannerType::none:
      return std::make_unique<GoalPlanner>(config.coni_oa);
    case PlannerType::ego_planner:
      return std::make_unique<EgoPlanner>(config.ego_planner, config.grid_map, config.reference);
    case PlannerType::vo:
      return std::make_unique<VoPlanner>(config.vo, config.reference);
    case PlannerType::avo:
      return std::make_unique<AvoPlanner>(config.avo, config.reference);
  }
  return nullptr;
}

}  // namespace conisim
