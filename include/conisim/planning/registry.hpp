#pragma once
// The planner registry: planners by name, each with its factory, its traits and the parameter
// sections (planner.<section>) it reads, in the manner of OMPL's planner allocators. A planner
// registers itself in its own source file with CONISIM_REGISTER_PLANNERS and one CMake line
// (conisim_planner_sources in src/CMakeLists.txt); no shared enum, switch or config struct
// names it (docs/extending.md). Sections are declared by the planners that read them: the first
// declaration fixes a section's type, defaults and its place in the resolved configuration, and a
// second planner reading the same section (coni_oa's field for foa_pointmass, the baselines'
// planner.reference grid) declares it with the same type.
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "conisim/core/param_section.hpp"
#include "conisim/planning/planner.hpp"
#include "conisim/planning/reference.hpp"

namespace conisim {

struct PlannerConfig;

/// What the rest of conisim needs to know about a planner without knowing the planner.
struct PlannerTraits {
  /// One of the paper's baselines (Ego-Planner, VO, AVO; docs/baselines.md).
  bool baseline = false;
  /// Returns points on planner.reference's grid (the baselines, python, plugins); otherwise on
  /// the grid its grid() function gives (CoNi-OA's own horizon and dt).
  bool reference_grid = false;
  /// Its reference is the task's own trajectory, sampled on the controller's horizon (`none`):
  /// the NMPC's dt is not checked against a planner grid.
  bool task_passthrough = false;
};

struct PlannerEntry {
  std::string name;
  std::string summary;  // one line, for --help and docs
  PlannerTraits traits;
  std::vector<std::string> sections;  // the planner.<section>s it reads
  /// The planner, from the configuration (its sections: PlannerConfig::params). Throws InputError
  /// for a configuration it cannot run (a missing bridge, a library that does not load).
  std::unique_ptr<LocalPlanner> (*make)(const PlannerConfig& config) = nullptr;
  /// Its output grid (horizon, dt, theta_low); null: planner.reference.
  ReferenceParams (*grid)(const PlannerConfig& config) = nullptr;
  /// The section holding that grid's keys, for messages ("coni_oa"; empty: "reference").
  std::string grid_section;
  /// Checks that apply when this planner is planner.type (ValidationError, key relative to planner).
  void (*validate)(const PlannerConfig& config) = nullptr;
};

class PlannerRegistry {
 public:
  /// Declares a section (first time: its type and defaults) or checks that a planner reading an
  /// already-declared one agrees on its type.
  template <class P> void section(const std::string& name, P defaults = P{}) {
    for (const auto& s : sections_)
      if (s.name == name) {
        if (*s.type != typeid(P)) throw std::logic_error("planner section '" + name + "' declared with two types");
        return;
      }
    sections_.push_back({name, &typeid(P), ParamSection::of<P>(std::move(defaults))});
  }
  /// Adds a planner; its name must be new and its sections declared.
  void add(PlannerEntry entry);

  const PlannerEntry* find(std::string_view name) const;
  std::vector<std::string> names() const;
  const std::vector<PlannerEntry>& entries() const { return entries_; }

  struct Section {
    std::string name;
    const std::type_info* type;
    ParamSection defaults;
  };
  const std::vector<Section>& sections() const { return sections_; }

 private:
  std::vector<PlannerEntry> entries_;
  std::vector<Section> sections_;
};

/// The planners built into this program, registered on first use in src/CMakeLists.txt's order;
/// never changed after.
const PlannerRegistry& planner_registry();

}  // namespace conisim

/// In a planner's source file, inside namespace conisim:
///   CONISIM_REGISTER_PLANNERS(coni_oa) { r.section<ConiOaParams>("coni_oa"); r.add({...}); }
/// The tag names the function the generated registration list calls: src/CMakeLists.txt's
/// `conisim_planner_sources(TAG coni_oa SOURCES planning/coni_oa.cpp)`, in that file's order.
#define CONISIM_REGISTER_PLANNERS(tag) void register_planners_##tag(PlannerRegistry& r)
