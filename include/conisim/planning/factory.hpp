#pragma once
// The `planner` section (configs/planners.yaml): planner.type names a registered planner
// (registry.hpp); every registered section is a sub-section, planner.<section>.<key>.
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "conisim/core/field_visitor.hpp"
#include "conisim/planning/planner.hpp"
#include "conisim/planning/reference.hpp"
#include "conisim/planning/registry.hpp"

namespace conisim {

/// What the stack flies after a plan that failed (PlanStatus::failed: a planner that threw or
/// returned an unusable plan; the built-in planners never fail so, a plugin or Python planner
/// may). The paper's planners never fail, so it is silent; a testbed must not score a method that
/// fails as one that works (docs/extending.md, "A method that fails"). end_trial: the trial ends
/// as planner_failed, a failure; task_reference: the UAV follows the task's own reference (what
/// `none` flies) and the trial goes on; last_plan: the latest good plan, aged as it is (the task's
/// reference before any). The failures are counted in planner_failed whatever the choice.
enum class PlanFailurePolicy { end_trial, task_reference, last_plan };
inline constexpr EnumLabel<PlanFailurePolicy> kPlanFailurePolicyLabels[] = {
    {PlanFailurePolicy::end_trial, "end_trial"},
    {PlanFailurePolicy::task_reference, "task_reference"},
    {PlanFailurePolicy::last_plan, "last_plan"}};
inline std::span<const EnumLabel<PlanFailurePolicy>> enum_labels(PlanFailurePolicy) { return kPlanFailurePolicyLabels; }

struct PlannerConfig {
  std::string type = "coni_oa";  // a registered planner (planner_registry().names())
  PlanFailurePolicy on_failure = PlanFailurePolicy::end_trial;
  /// One entry per registered section, in registration order, with its defaults.
  std::vector<std::pair<std::string, ParamSection>> sections;

  PlannerConfig();

  template <class A> void visit(A& a) {
    LabelField t = type_field();
    a("type", t, "", Check::any());
    type = t.labels[t.index];
    a("on_failure", on_failure, "", Check::any());
    for (auto& [name, s] : sections) a(name.c_str(), s);
  }
  /// Each section's own validate() and the chosen planner's checks; keys relative to `planner`.
  void validate() const;

  /// The values of a registered section (std::logic_error for an unknown name or another type).
  template <class P> const P& params(const std::string& section) const { return find(section).get<P>(); }
  template <class P> P& params(const std::string& section) { return find(section).get<P>(); }

  /// The registry entry of planner.type (std::logic_error if it is not registered).
  const PlannerEntry& entry() const;
  bool baseline() const { return entry().traits.baseline; }
  bool reference_grid() const { return entry().traits.reference_grid; }
  /// The points the planner returns: (horizon, dt, theta_low) of its grid.
  ReferenceParams output() const;
  /// The key of the output grid's dt, for messages ("planner.reference.dt_s").
  std::string output_dt_key() const;

 private:
  LabelField type_field() const;
  const ParamSection& find(const std::string& section) const;
  ParamSection& find(const std::string& section);
};

/// The planner planner.type names (PlannerEntry::make). Throws InputError when it cannot be made.
std::unique_ptr<LocalPlanner> make_planner(const PlannerConfig& config);

/// planner.type python: the factory is the Python bridge's (src/pybridge), installed once at
/// start-up by the program that has an interpreter (the conisim executable, the Python module).
/// Without one, the python planner refuses to be made, with a message.
using ExternalPlannerFactory = std::unique_ptr<LocalPlanner> (*)(const PlannerConfig& config);
void set_python_planner_factory(ExternalPlannerFactory factory);
ExternalPlannerFactory python_planner_factory();

}  // namespace conisim
