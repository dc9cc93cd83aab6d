#pragma once
// planner.python: the options of planner.type python (docs/python.md). The planner itself lives
// above the UAV side (src/pybridge: it needs an interpreter); planning registers its name, its
// section and its traits, and calls the bridge's factory.
#include <string>

#include "conisim/core/field_visitor.hpp"
#include "conisim/core/fields.hpp"

namespace conisim {

/// planner.type python: `module.callable(observation) -> reference`, called at the planner's rate
/// with numpy arrays (docs/python.md). Its reference grid is planner.reference's.
struct PythonPlannerParams {
  std::string module;             // imported once per process (e.g. "foa_numpy" for examples/foa_numpy.py)
  std::string callable = "plan";  // the function (or callable object) in it
  std::string path;  // directories put first on sys.path, ':'-separated (relative: to the working directory)
  /// The planner's own parameters, handed to it as obs["params"] (numbers, booleans and strings
  /// as Python values); any key, so a campaign axis sweeps planner.python.params.NAME like any key.
  ScalarMap params;

  template <class A> void visit(A& a) {
    a("module", module, "", Check::any());
    a("callable", callable, "", Check::any());
    a("path", path, "", Check::any());
    a("params", params, "", Check::any());
  }
};

}  // namespace conisim
