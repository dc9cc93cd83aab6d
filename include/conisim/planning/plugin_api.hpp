#pragma once
// Planners in a shared library built outside conisim, run as planner.type plugin
// (docs/extending.md). A plugin library lists its planners once:
//
//   #include <conisim/planning/plugin_api.hpp>
//   struct MyParams { double gain = 1.0; template <class A> void visit(A& a) { a("gain", gain, "1/s",
//   Check::positive()); } }; class MyPlanner final : public conisim::LocalPlanner {
//    public:
//     MyPlanner(const MyParams& p, const conisim::ReferenceParams& grid);
//     ...
//   };
//   CONISIM_EXPORT_PLANNER_PLUGINS(conisim::planner_plugin<MyPlanner, MyParams>("my_planner", "what it does"))
//
// and a scenario runs it with planner.type: plugin, planner.plugin.library: path/to/libmy.so,
// planner.plugin.name: my_planner, planner.plugin.params: {gain: 2}. A plugin planner sees what a
// built-in sees (PlannerInput: the observation in N, the task's goal and trajectory, the budget)
// and nothing else; it returns points on planner.reference's grid (`grid`). conisim calls it
// through a guard: an exception or a non-finite or empty plan is the tick's `failed` status.
#include <memory>
#include <span>

#include "conisim/core/param_section.hpp"
#include "conisim/core/plugin_library.hpp"
#include "conisim/planning/planner.hpp"
#include "conisim/planning/reference.hpp"

namespace conisim {

struct PlannerPlugin {
  const char* name;
  const char* summary;
  ParamSection (*default_params)();
  std::unique_ptr<LocalPlanner> (*make)(const ParamSection& params, const ReferenceParams& grid);
};

struct PlannerPluginKind {
  static constexpr const char* kSymbol = "conisim_planner_plugins";
  static constexpr const char* kWhat = "planner";
  static constexpr const char* kNoun = "planner";
};
using PlannerPluginManifest = PluginManifest<PlannerPlugin, PlannerPluginKind>;

/// The entry of a planner class constructible from (const Params&, const ReferenceParams&).
template <class Planner, class Params> PlannerPlugin planner_plugin(const char* name, const char* summary) {
  return {name, summary, [] { return ParamSection::of<Params>(); },
          [](const ParamSection& p, const ReferenceParams& grid) -> std::unique_ptr<LocalPlanner> {
            return std::make_unique<Planner>(p.get<Params>(), grid);
          }};
}

/// planner.plugin: the library, the planner's name, the library's hash and the planner's params.
using PlannerPluginParams = PluginParams<PlannerPluginManifest>;

}  // namespace conisim

/// Exports the library's planners (once per library, at namespace scope).
#define CONISIM_EXPORT_PLANNER_PLUGINS(...) \
  CONISIM_DEFINE_PLUGIN_MANIFEST(::conisim::PlannerPluginManifest, conisim_planner_plugins, __VA_ARGS__)
