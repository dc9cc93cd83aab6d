// A plugin that says it was built against another conisim: its manifest is refused before any
// of it is used (tests/plugin/plugin_test.cpp).
#include <conisim/planning/plugin_api.hpp>

namespace {
class Never final : public conisim::LocalPlanner {
 public:
  Never(const conisim::ReferenceParams&, const conisim::ReferenceParams&) {}
  const char* name() const override { return "never"; }
  conisim::PlanSummary plan(const conisim::PlannerInput&, conisim::ReferenceTrajectory*) override { return {}; }
};
}  // namespace

extern "C" __attribute__((visibility("default"))) const void* conisim_planner_plugins() {
  static const conisim::PlannerPlugin list[] = {
      conisim::planner_plugin<Never, conisim::ReferenceParams>("never", "built against another conisim")};
  static const conisim::PlannerPluginManifest m{
      conisim::PluginHeader{conisim::kPluginAbiVersion + 1, "0.0.1", "some other compiler"},
      std::span<const conisim::PlannerPlugin>(list)};
  return &m;
}
