#include "conisim/planning/registry.hpp"

#include <algorithm>

#include "conisim/planning/factory.hpp"

namespace conisim {

void register_builtin_planners(PlannerRegistry& r);  // generated from src/CMakeLists.txt

void PlannerRegistry::add(PlannerEntry entry) {
  if (entry.name.empty() || !entry.make) throw std::logic_error("a planner needs a name and a factory");
  if (find(entry.name)) throw std::logic_error("planner '" + entry.name + "' registered twice");
  for (const auto& s : entry.sections)
    if (std::none_of(sections_.begin(), sections_.end(), [&](const Section& d) { return d.name == s; }))
      throw std::logic_error("planner '" + entry.name + "' reads section '" + s + "', which nobody declared");
  entries_.push_back(std::move(entry));
}

const PlannerEntry* PlannerRegistry::find(std::string_view name) const {
  for (const auto& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

std::vector<std::string> PlannerRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.name);
  return out;
}

const PlannerRegistry& planner_registry() {
  static const PlannerRegistry registry = [] {
    PlannerRegistry r;
    register_builtin_planners(r);
    return r;
  }();
  return registry;
}

// ---------------------------------------------------------------------------------------------
// PlannerConfig over the registry.
PlannerConfig::PlannerConfig() {
  for (const auto& s : planner_registry().sections()) sections.emplace_back(s.name, s.defaults);
}

LabelField PlannerConfig::type_field() const {
  LabelField t;
  t.labels = planner_registry().names();
  const auto it = std::find(t.labels.begin(), t.labels.end(), type);
  t.index = it == t.labels.end() ? 0 : static_cast<std::size_t>(it - t.labels.begin());
  return t;
}

const ParamSection& PlannerConfig::find(const std::string& section) const {
  for (const auto& [name, s] : sections)
    if (name == section) return s;
  throw std::logic_error("no planner section '" + section + "' is registered");
}
ParamSection& PlannerConfig::find(const std::string& section) {
  return const_cast<ParamSection&>(static_cast<const PlannerConfig&>(*this).find(section));
}

const PlannerEntry& PlannerConfig::entry() const {
  const PlannerEntry* e = planner_registry().find(type);
  if (!e) throw std::logic_error("planner '" + type + "' is not registered");
  return *e;
}

ReferenceParams PlannerConfig::output() const {
  const PlannerEntry& e = entry();
  return e.grid ? e.grid(*this) : params<ReferenceParams>("reference");
}

std::string PlannerConfig::output_dt_key() const {
  const PlannerEntry& e = entry();
  return "planner." + (e.grid && !e.grid_section.empty() ? e.grid_section : std::string("reference")) + ".dt_s";
}

void PlannerConfig::validate() const {
  for (const auto& [name, s] : sections) {
    try {
      s.validate();
    } catch (const ValidationError& e) {
      throw ValidationError(name + "." + e.key, e.what());
    }
  }
  const PlannerEntry* e = planner_registry().find(type);
  if (!e) throw ValidationError("type", "unknown planner '" + type + "'");
  if (e->validate) e->validate(*this);
}

std::unique_ptr<LocalPlanner> make_planner(const PlannerConfig& config) { return config.entry().make(config); }

}  // namespace conisim
