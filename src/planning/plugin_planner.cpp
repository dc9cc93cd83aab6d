// planner.type plugin: a planner from a shared library (planning/plugin_api.hpp), behind a guard
// that turns what a foreign planner may do wrong into the tick's `failed` status.
#include <cmath>

#include "conisim/core/foreign_code.hpp"
#include "conisim/planning/factory.hpp"
#include "conisim/planning/plugin_api.hpp"

namespace conisim {
namespace {

class GuardedPlanner final : public LocalPlanner {
 public:
  GuardedPlanner(std::unique_ptr<LocalPlanner> inner, std::string name, const std::string& library)
      : inner_(std::move(inner)), name_(std::move(name)), what_("plugin planner '" + name_ + "' (" + library + ")") {}
  const char* name() const override { return name_.c_str(); }

  PlanSummary plan(const PlannerInput& in, ReferenceTrajectory* out) override {
    PlanSummary s;
    try {
      const ForeignCodeScope running(what_.c_str());
      s = inner_->plan(in, out);
    } catch (const std::exception& e) {
      return fail(in, out, "plugin planner " + name_ + " threw: " + e.what());
    } catch (...) {
      return fail(in, out, "plugin planner " + name_ + " threw a non-standard exception");
    }
    if (s.status == PlanStatus::failed) return fail(in, out, std::move(s.message));
    if (s.status == PlanStatus::invalid_input) return s;
    if (out->points.empty()) return fail(in, out, "plugin planner " + name_ + " returned no points");
    if (!(out->dt_s > 0.0) || !std::isfinite(out->dt_s))
      return fail(in, out, "plugin planner " + name_ + " returned a non-positive or non-finite dt");
    for (std::size_t i = 0; i < out->points.size(); ++i) {
      const ReferencePoint& p = out->points[i];
      if (!p.p_NB_N.allFinite() || !p.v_NB_N.allFinite() || !p.q_NB.coeffs().allFinite() || !p.u.allFinite() ||
          !std::isfinite(p.t_s))
        return fail(in, out, "plugin planner " + name_ + " returned a non-finite value at point " + std::to_string(i));
      if (std::abs(p.q_NB.norm() - 1.0) > 1e-3)
        return fail(in, out,
                    "plugin planner " + name_ + ": point " + std::to_string(i) + "'s q is not a unit quaternion");
    }
    return s;
  }

 private:
  // What the UAV follows while the planner fails: the task's own reference (as for python).
  static PlanSummary fail(const PlannerInput& in, ReferenceTrajectory* out, std::string why) {
    out->dt_s = in.task_dt_s;
    out->points.assign(in.task_N.begin(), in.task_N.end());
    return {PlanStatus::failed, std::move(why)};
  }
  std::unique_ptr<LocalPlanner> inner_;
  std::string name_;
  std::string what_;  // for the fatal-signal report
};

std::unique_ptr<LocalPlanner> make_plugin_planner(const PlannerConfig& c) {
  PlannerPluginParams p = c.params<PlannerPluginParams>("plugin");
  const PlannerPlugin& entry = p.resolved_entry();
  std::unique_ptr<LocalPlanner> inner;
  try {
    inner = entry.make(p.params, c.params<ReferenceParams>("reference"));
  } catch (const std::exception& e) {
    throw InputError("plugin planner " + p.name + " (" + p.library + "): its constructor threw: " + e.what());
  }
  if (!inner) throw InputError("plugin planner " + p.name + " (" + p.library + ") made no planner");
  return std::make_unique<GuardedPlanner>(std::move(inner), p.name, p.library);
}

void validate_plugin(const PlannerConfig& c) {
  try {
    c.params<PlannerPluginParams>("plugin").require_set();
  } catch (const ValidationError& e) {
    throw ValidationError("plugin." + e.key, e.what());
  }
}

}  // namespace

CONISIM_REGISTER_PLANNERS(plugin) {
  r.section<ReferenceParams>("reference");
  r.section<PlannerPluginParams>("plugin");
  PlannerEntry e;
  e.name = "plugin";
  e.summary = "a planner from a shared library (planner.plugin; docs/extending.md)";
  e.traits.reference_grid = true;
  e.sections = {"plugin", "reference"};
  e.make = &make_plugin_planner;
  e.validate = &validate_plugin;
  r.add(std::move(e));
}

}  // namespace conisim
