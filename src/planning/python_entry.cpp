// planner.type python: registered here (its name, its section, its traits); made by the Python
// bridge's factory (src/pybridge), which the programs with an interpreter install at start-up.
#include "conisim/planning/factory.hpp"
#include "conisim/planning/python_params.hpp"

namespace conisim {
namespace {

// Set once at start-up (set_python_planner_factory), read when trials build their planners.
ExternalPlannerFactory g_python_factory = nullptr;

std::unique_ptr<LocalPlanner> make_python(const PlannerConfig& c) {
  if (!g_python_factory)
    throw InputError(
        "planner.type python needs the Python bridge, which this program does not have "
        "(the conisim executable and the conisim Python module do; docs/python.md)");
  return g_python_factory(c);
}

void validate_python(const PlannerConfig& c) {
  if (c.params<PythonPlannerParams>("python").module.empty())
    throw ValidationError("python.module", "planner.type python needs the module to import (planner.python.module)");
}

}  // namespace

void set_python_planner_factory(ExternalPlannerFactory factory) { g_python_factory = factory; }
ExternalPlannerFactory python_planner_factory() { return g_python_factory; }

CONISIM_REGISTER_PLANNERS(python) {
  r.section<ReferenceParams>("reference");
  r.section<PythonPlannerParams>("python");
  PlannerEntry e;
  e.name = "python";
  e.summary = "a function written in Python (planner.python; docs/python.md)";
  e.traits.reference_grid = true;
  e.sections = {"python", "reference"};
  e.make = &make_python;
  e.validate = &validate_python;
  r.add(std::move(e));
}

}  // namespace conisim
