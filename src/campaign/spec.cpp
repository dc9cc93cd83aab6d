#include "conisim/campaign/spec.hpp"

#include "conisim/core/input_file.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

#include "conisim/config/document.hpp"
#include "conisim/core/error.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/planning/plugin_api.hpp"

namespace conisim {

namespace {
using Kind = ConfigError::Kind;

// Axis and level names make the trial keys ("axis=level/.../trial=k") and fields of the
// journal's tab-separated lines.
constexpr const char* kNameRule = "names are non-empty, without '/', '=' or control characters (they form trial keys)";
bool valid_name(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (c == '/' || c == '=' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
  return true;
}

[[noreturn]] void fail(Kind kind, const ConfigNode& at, const std::string& key, const std::string& msg) {
  throw ConfigError(kind, at.mark, key, msg);
}

std::string scalar(const ConfigNode& n, const std::string& key) {
  std::string s;
  read_config_value(n, key, s);
  return s;
}

/// A list of "key.path=value" overrides; marks gets where each is written.
std::vector<std::string> overrides(const ConfigNode& n, const std::string& key, std::vector<SourceMark>* marks) {
  if (n.type != ConfigNode::Type::sequence) config_type_error(n, key, "a list of \"key.path=value\" strings");
  std::vector<std::string> out;
  for (const ConfigNode& item : n.items) {
    const std::string s = scalar(item, key);
    if (s.find('=') == std::string::npos)
      fail(Kind::invalid, item, key, "expected \"key.path=value\", got \"" + s + "\"");
    out.push_back(s);
    marks->push_back(item.mark);
  }
  return out;
}

CampaignAxis read_axis(const ConfigNode& a, const std::string& path) {
  if (a.type != ConfigNode::Type::map)
    config_type_error(a, path, "a mapping with `axis` and `key`/`values` or `levels`");
  check_config_keys(a, path + ".", {"axis", "paired", "key", "values", "levels"});
  CampaignAxis axis;
  const ConfigNode* name = a.find("axis");
  if (!name) fail(Kind::invalid, a, path + ".axis", "required: the axis' name");
  axis.name = scalar(*name, path + ".axis");
  if (!valid_name(axis.name)) fail(Kind::invalid, *name, path + ".axis", "'" + axis.name + "': " + kNameRule);
  if (const ConfigNode* p = a.find("paired")) read_config_value(*p, path + ".paired", axis.paired);
  const ConfigNode *key = a.find("key"), *values = a.find("values"), *levels = a.find("levels");
  const bool by_key = key || values, by_levels = levels != nullptr;
  if (by_key == by_levels) fail(Kind::invalid, a, path, "give either `key` with `values`, or `levels`");
  if (by_key) {
    if (!key || !values || values->type != ConfigNode::Type::sequence)
      fail(Kind::invalid, a, path, "`key` needs `values`, a list");
    const std::string k = scalar(*key, path + ".key");
    for (const ConfigNode& v : values->items) {
      const std::string text = flow_yaml(v);
      axis.levels.push_back({v.type == ConfigNode::Type::scalar ? v.scalar : text, {k + "=" + text}, {v.mark}});
    }
  } else {
    if (levels->type != ConfigNode::Type::map)
      config_type_error(*levels, path + ".levels", "a mapping: level name -> list of overrides");
    for (const auto& [name_text, list] : levels->entries) {
      CampaignLevel level;
      level.name = name_text;
      level.overrides = overrides(list, path + ".levels." + level.name, &level.marks);
      axis.levels.push_back(std::move(level));
    }
  }
  if (axis.levels.empty()) fail(Kind::invalid, a, path, "an axis needs at least one level");
  std::set<std::string> level_names;
  for (const auto& l : axis.levels)
    if (!valid_name(l.name))
      fail(Kind::invalid, a, path, "level name '" + l.name + "': " + kNameRule);
    else if (!level_names.insert(l.name).second)
      fail(Kind::invalid, a, path, "two levels are named '" + l.name + "' (trial keys would collide)");
  return axis;
}
}  // namespace

namespace {
/// Loads the base with `overrides` (marks[k] is where overrides[k] is written); an error in an
/// override is re-raised at its line in the campaign file, naming the cell.
void check_overrides(CampaignSpec& spec, const std::vector<std::string>& overrides,
                     const std::vector<SourceMark>& marks, const std::string& cell) {
  LoadOptions o;
  o.overrides = overrides;
  try {
    const Scenario s = load_scenario(spec.base, o).scenario;
    for (const std::string& h :
         {s.planner.params<PlannerPluginParams>("plugin").sha256, s.uav_controller.plugin.sha256})
      if (!h.empty() && std::find(spec.code_hashes.begin(), spec.code_hashes.end(), h) == spec.code_hashes.end())
        spec.code_hashes.insert(std::upper_bound(spec.code_hashes.begin(), spec.code_hashes.end(), h), h);
  } catch (const ConfigError& e) {
    // The loader names an override "--set #k '...'" (1-based k).
    const std::string& f = e.mark().file;
    if (!f.starts_with("--set #")) throw;
    const std::size_t k = std::strtoull(f.c_str() + 7, nullptr, 10);
    if (k < 1 || k > marks.size()) throw;
    throw ConfigError(e.kind(), marks[k - 1], e.key_path(), e.message() + " (in cell " + cell + ")");
  }
}

/// The level index per axis of cell `cell` (row-major, the last axis fastest).
std::vector<int> cell_levels(const CampaignSpec& spec, std::int64_t cell) {
  std::vector<int> levels(spec.axes.size());
  for (std::size_t i = spec.axes.size(); i-- > 0;) {
    const auto n = static_cast<std::int64_t>(spec.axes[i].levels.size());
    levels[i] = static_cast<int>(cell % n);
    cell /= n;
  }
  return levels;
}

void check_cells(CampaignSpec& spec, std::int64_t cells) {
  const auto add_level = [&](std::vector<std::string>* o, std::vector<SourceMark>* m, std::string* cell,
                             const CampaignAxis& a, const CampaignLevel& l) {
    o->insert(o->end(), l.overrides.begin(), l.overrides.end());
    m->insert(m->end(), l.marks.begin(), l.marks.end());
    *cell += (cell->empty() ? "" : "/") + a.name + "=" + l.name;
  };
  if (cells <= kMaxCheckedCells) {
    for (std::int64_t c = 0; c < cells; ++c) {
      std::vector<std::string> o = spec.overrides;
      std::vector<SourceMark> m = spec.override_marks;
      std::string cell;
      const std::vector<int> level = cell_levels(spec, c);
      for (std::size_t i = 0; i < spec.axes.size(); ++i)
        add_level(&o, &m, &cell, spec.axes[i], spec.axes[i].levels[static_cast<std::size_t>(level[i])]);
      check_overrides(spec, o, m, cell.empty() ? "(the only one)" : cell);
    }
    return;
  }
  for (const auto& a : spec.axes)
    for (const auto& l : a.levels) {
      std::vector<std::string> o = spec.overrides;
      std::vector<SourceMark> m = spec.override_marks;
      std::string cell;
      add_level(&o, &m, &cell, a, l);
      check_overrides(
          spec, o, m,
          cell + " (levels checked one at a time: more than " + std::to_string(kMaxCheckedCells) + " cells)");
    }
}
}  // namespace

CampaignSpec load_campaign(const std::filesystem::path& file) {
  // The scenario loader's parser: located errors, duplicate keys refused, unknown keys suggested.
  const ConfigNode root = read_config_file(file, "campaign file");
  const ConfigNode* c = root.type == ConfigNode::Type::map ? root.find("campaign") : nullptr;
  if (!c)
    throw ConfigError(Kind::invalid, {file.string(), 1, 1}, "campaign", "a campaign file has one `campaign:` section");
  check_config_keys(root, "", {"campaign"});
  if (c->type != ConfigNode::Type::map) config_type_error(*c, "campaign", "a mapping");
  check_config_keys(*c, "campaign.", {"name", "base", "seed", "trials", "set", "time_series", "matrix"});
  CampaignSpec spec;
  spec.file = file;
  const ConfigNode* name = c->find("name");
  if (!name) fail(Kind::invalid, *c, "campaign.name", "required");
  spec.name = scalar(*name, "campaign.name");
  const ConfigNode* base = c->find("base");
  if (!base) fail(Kind::invalid, *c, "campaign.base", "required: the base scenario file");
  spec.base = file.parent_path() / scalar(*base, "campaign.base");
  // The reason, not a throw: a name too long for the file system, or a directory, is a config
  // error at the key (found by the campaign fuzzer: std::filesystem::exists threw).
  const InputFileCheck base_file = check_input_file(spec.base, "base scenario", kMaxYamlFileBytes);
  if (base_file.problem == InputFileProblem::not_found)
    fail(Kind::missing_file, *base, "campaign.base", "no such scenario: " + spec.base.string());
  if (base_file.problem != InputFileProblem::none)
    fail(Kind::missing_file, *base, "campaign.base", spec.base.string() + ": " + base_file.reason);
  if (const ConfigNode* n = c->find("seed")) read_config_value(*n, "campaign.seed", spec.seed);
  const ConfigNode* trials = c->find("trials");
  if (trials) read_config_value(*trials, "campaign.trials", spec.trials, "-", Check::at_least(1));
  if (const ConfigNode* n = c->find("set")) spec.overrides = overrides(*n, "campaign.set", &spec.override_marks);
  if (const ConfigNode* n = c->find("time_series"))
    spec.time_series = read_config_enum<TimeSeriesMode>(*n, "campaign.time_series");
  if (const ConfigNode* m = c->find("matrix")) {
    if (m->type != ConfigNode::Type::sequence) config_type_error(*m, "campaign.matrix", "a list of axes");
    std::set<std::string> names;
    std::map<std::string, std::string> key_axis;  // a key an axis sets -> that axis
    for (std::size_t i = 0; i < m->items.size(); ++i) {
      const std::string path = "campaign.matrix[" + std::to_string(i) + "]";
      CampaignAxis axis = read_axis(m->items[i], path);
      if (!names.insert(axis.name).second)
        fail(Kind::invalid, *m->items[i].find("axis"), path + ".axis", "duplicate axis '" + axis.name + "'");
      // Two axes setting one key: the later would override the earlier in every cell, and half
      // the matrix would be the same trials under other names.
      std::set<std::string> keys;
      for (const auto& l : axis.levels)
        for (const auto& o : l.overrides) keys.insert(o.substr(0, o.find('=')));
      for (const auto& k : keys)
        if (const auto [it, fresh] = key_axis.emplace(k, axis.name); !fresh)
          fail(Kind::invalid, m->items[i], path,
               "axes '" + it->second + "' and '" + axis.name + "' both set " + k + ": one would override the other");
      spec.axes.push_back(std::move(axis));
    }
  }
  std::int64_t cells = 1;
  for (const auto& a : spec.axes) {
    cells *= static_cast<std::int64_t>(a.levels.size());
    if (cells > kMaxCampaignTrials) break;
  }
  if (cells > kMaxCampaignTrials / spec.trials)
    fail(Kind::out_of_range, trials ? *trials : *c, "campaign.trials",
         "the matrix expands to more than " + std::to_string(kMaxCampaignTrials) + " trials (cells x trials)");
  check_cells(spec, cells);
  return spec;
}

std::vector<CampaignTrial> expand_campaign(const CampaignSpec& spec) {
  std::int64_t cells = 1;
  for (const auto& a : spec.axes) cells *= static_cast<std::int64_t>(a.levels.size());
  std::vector<CampaignTrial> out;
  out.reserve(static_cast<std::size_t>(cells * spec.trials));
  for (std::int64_t cell = 0; cell < cells; ++cell) {
    const std::vector<int> levels = cell_levels(spec, cell);
    std::string cell_key, group_key;
    for (std::size_t i = 0; i < spec.axes.size(); ++i) {
      const std::string part =
          spec.axes[i].name + "=" + spec.axes[i].levels[static_cast<std::size_t>(levels[i])].name + "/";
      cell_key += part;
      if (!spec.axes[i].paired) group_key += part;
    }
    for (int k = 0; k < spec.trials; ++k) {
      CampaignTrial t;
      t.index = cell * spec.trials + k;
      t.cell = cell;
      t.levels = levels;
      t.trial = k;
      // Common random numbers: the seed knows the unpaired levels and k only.
      t.seed = derive_seed(spec.seed, "campaign_trial/" + group_key + "trial=" + std::to_string(k));
      t.key = cell_key + "trial=" + std::to_string(k);
      out.push_back(std::move(t));
    }
  }
  return out;
}

std::vector<std::string> trial_overrides(const CampaignSpec& spec, const CampaignTrial& trial) {
  std::vector<std::string> o = spec.overrides;
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const auto& lv = spec.axes[i].levels[static_cast<std::size_t>(trial.levels[i])].overrides;
    o.insert(o.end(), lv.begin(), lv.end());
  }
  o.push_back("sim.seed=" + std::to_string(trial.seed));
  return o;
}

}  // namespace conisim
