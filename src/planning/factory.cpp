#include "conisim/planning/factory.hpp"

#include <stdexcept>

namespace conisim {

void PlannerConfig::validate() const {
  if (type == PlannerType::python && python.module.empty())
    throw ValidationError("python.module", "planner.type python needs the module to import (planner.python.module)");
  try {
    grid_map.validate();
  } catch (const ValidationError& e) {
    throw ValidationError("grid_map." + e.key, e.what());
  }
}

namespace {
// Set once at start-up (set_external_planner_factory), read when trials build their planners.
ExternalPlannerFactory python_factory = nullptr;
}  // namespace

void set_external_planner_factory(PlannerType type, ExternalPlannerFactory factory) {
  if (type != PlannerType::python) throw std::invalid_argument("only planner.type python is made outside planning/");
  python_factory = factory;
}

std::unique_ptr<LocalPlanner> make_planner(const PlannerConfig& config) {
  switch (config.type) {
    case PlannerType::python:
      if (!python_factory)
        throw InputError(
            "planner.type python needs the Python bridge, which this program does not have "
            "(the conisim executable and the conisim Python module do; docs/python.md)");
      return python_factory(config);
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
