#include "conisim/config/campaign.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "conisim/config/error.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/math/rng.hpp"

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

struct Reader {
  std::string file;
  SourceMark mark(const YAML::Node& n) const { return {file, n.Mark().line + 1, n.Mark().column + 1}; }
  [[noreturn]] void fail(Kind kind, const YAML::Node& at, const std::string& key, const std::string& msg) const {
    throw ConfigError(kind, mark(at), key, msg);
  }
  void only_keys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> allowed) const {
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      bool ok = false;
      std::string list;
      for (const char* a : allowed) ok = ok || k == a, list += std::string(list.empty() ? "" : ", ") + a;
      if (!ok) throw ConfigError(Kind::unknown_key, mark(kv.first), path + k, "unknown key (expected one of: " + list + ")");
    }
  }
  std::string scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(Kind::wrong_type, n, key, "expected a scalar");
    return n.Scalar();
  }
  std::vector<std::string> strings(const YAML::Node& n, const std::string& key, std::vector<SourceMark>* marks) const {
    if (!n.IsSequence()) fail(Kind::wrong_type, n, key, "expected a list of \"key.path=value\" strings");
    std::vector<std::string> out;
    for (const auto& item : n) {
      const std::string s = scalar(item, key);
      if (s.find('=') == std::string::npos) fail(Kind::invalid, item, key, "expected \"key.path=value\", got \"" + s + "\"");
      out.push_back(s);
      marks->push_back(mark(item));
    }
    return out;
  }
  template <class T> T number(const YAML::Node& n, const std::string& key, const char* expected) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(Kind::wrong_type, n, key, std::string("expected ") + expected);
    }
  }
};
}  // namespace

namespace {
/// Loads the base with `overrides` (marks[k] is where overrides[k] is written); an error in an
/// override is re-raised at its line in the campaign file, naming the cell.
void check_overrides(const CampaignSpec& spec, const std::vector<std::string>& overrides, const std::vector<SourceMark>& marks,
                     const std::string& cell) {
  LoadOptions o;
  o.overrides = overrides;
  try {
    load_scenario(spec.base, o);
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

void check_cells(const CampaignSpec& spec, std::int64_t cells) {
  const auto add_level = [&](std::vector<std::string>* o, std::vector<SourceMark>* m, std::string* cell, const CampaignAxis& a,
                             const CampaignLevel& l) {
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
      check_overrides(spec, o, m, cell + " (levels checked one at a time: more than " + std::to_string(kMaxCheckedCells) + " cells)");
    }
}
}  // namespace

CampaignSpec load_campaign(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(Kind::missing_file, {file.string(), 0, 0}, "", "cannot read the campaign file");
  std::stringstream text;
  text << in.rdbuf();
  Reader r{file.string()};
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw ConfigError(Kind::malformed_yaml, {file.string(), e.mark.line + 1, e.mark.column + 1}, "", "malformed YAML: " + e.msg);
  }
  if (!root.IsMap() || !root["campaign"]) throw ConfigError(Kind::invalid, {file.string(), 1, 1}, "campaign", "a campaign file has one `campaign:` section");
  r.only_keys(root, "", {"campaign"});
  const YAML::Node c = root["campaign"];
  if (!c.IsMap()) r.fail(Kind::wrong_type, c, "campaign", "expected a mapping");
  r.only_keys(c, "campaign.", {"name", "base", "seed", "trials", "set", "time_series", "matrix"});
  CampaignSpec spec;
  spec.file = file;
  if (!c["name"]) r.fail(Kind::invalid, c, "campaign.name", "required");
  spec.name = r.scalar(c["name"], "campaign.name");
  if (!c["base"]) r.fail(Kind::invalid, c, "campaign.base", "required: the base scenario file");
  const YAML::Node base = c["base"];
  spec.base = file.parent_path() / r.scalar(base, "campaign.base");
  if (!std::filesystem::exists(spec.base))
    r.fail(Kind::missing_file, base, "campaign.base", "no such scenario: " + spec.base.string());
  if (c["seed"]) spec.seed = r.number<std::uint64_t>(c["seed"], "campaign.seed", "a non-negative integer");
  if (c["trials"]) {
    spec.trials = r.number<int>(c["trials"], "campaign.trials", "an integer");
    if (spec.trials < 1) r.fail(Kind::out_of_range, c["trials"], "campaign.trials", "must be >= 1");
  }
  if (c["set"]) spec.overrides = r.strings(c["set"], "campaign.set", &spec.override_marks);
  if (c["time_series"]) {
    const std::string mode = r.scalar(c["time_series"], "campaign.time_series");
    bool known = false;
    for (const auto& e : enum_labels(TimeSeriesMode{}))
      if (mode == e.label) spec.time_series = e.value, known = true;
    if (!known) r.fail(Kind::invalid, c["time_series"], "campaign.time_series", "expected none, failures or all; got \"" + mode + "\"");
  }
  if (c["matrix"]) {
    const YAML::Node m = c["matrix"];
    if (!m.IsSequence()) r.fail(Kind::wrong_type, m, "campaign.matrix", "expected a list of axes");
    std::set<std::string> names;
    for (std::size_t i = 0; i < m.size(); ++i) {
      const YAML::Node a = m[i];
      const std::string path = "campaign.matrix[" + std::to_string(i) + "]";
      if (!a.IsMap()) r.fail(Kind::wrong_type, a, path, "expected a mapping with `axis` and `key`/`values` or `levels`");
      r.only_keys(a, path + ".", {"axis", "paired", "key", "values", "levels"});
      CampaignAxis axis;
      if (!a["axis"]) r.fail(Kind::invalid, a, path + ".axis", "required: the axis' name");
      axis.name = r.scalar(a["axis"], path + ".axis");
      if (!valid_name(axis.name)) r.fail(Kind::invalid, a["axis"], path + ".axis", "'" + axis.name + "': " + kNameRule);
      if (!names.insert(axis.name).second) r.fail(Kind::invalid, a["axis"], path + ".axis", "duplicate axis '" + axis.name + "'");
      if (a["paired"]) axis.paired = r.number<bool>(a["paired"], path + ".paired", "true or false");
      const bool by_key = a["key"] || a["values"], by_levels = static_cast<bool>(a["levels"]);
      if (by_key == by_levels) r.fail(Kind::invalid, a, path, "give either `key` with `values`, or `levels`");
      if (by_key) {
        if (!a["key"] || !a["values"] || !a["values"].IsSequence())
          r.fail(Kind::invalid, a, path, "`key` needs `values`, a list");
        const std::string key = r.scalar(a["key"], path + ".key");
        for (const auto& v : a["values"]) {
          YAML::Emitter e;
          e << YAML::Flow << v;
          axis.levels.push_back({v.IsScalar() ? v.Scalar() : e.c_str(), {key + "=" + e.c_str()}, {r.mark(v)}});
        }
      } else {
        const YAML::Node lv = a["levels"];
        if (!lv.IsMap()) r.fail(Kind::wrong_type, lv, path + ".levels", "expected a mapping: level name -> list of overrides");
        for (const auto& kv : lv) {
          CampaignLevel level;
          level.name = kv.first.Scalar();
          level.overrides = r.strings(kv.second, path + ".levels." + level.name, &level.marks);
          axis.levels.push_back(std::move(level));
        }
      }
      if (axis.levels.empty()) r.fail(Kind::invalid, a, path, "an axis needs at least one level");
      std::set<std::string> level_names;
      for (const auto& l : axis.levels)
        if (!valid_name(l.name))
          r.fail(Kind::invalid, a, path, "level name '" + l.name + "': " + kNameRule);
        else if (!level_names.insert(l.name).second)
          r.fail(Kind::invalid, a, path, "two levels are named '" + l.name + "' (trial keys would collide)");
      spec.axes.push_back(std::move(axis));
    }
  }
  std::int64_t cells = 1;
  for (const auto& a : spec.axes) {
    cells *= static_cast<std::int64_t>(a.levels.size());
    if (cells > kMaxCampaignTrials) break;
  }
  if (cells > kMaxCampaignTrials / spec.trials)
    r.fail(Kind::out_of_range, c["trials"] ? c["trials"] : c, "campaign.trials",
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
      const std::string part = spec.axes[i].name + "=" + spec.axes[i].levels[static_cast<std::size_t>(levels[i])].name + "/";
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
