#pragma once
// Checked YAML documents for the files that are not scenarios (campaign files, floors files),
// read by the scenario loader's own machinery: every key and value knows its file:line:column,
// duplicate keys are refused, unknown keys get a suggestion, and values are read by the same
// typed readers, so a bad value gives the same ConfigError a scenario gives. No yaml-cpp type
// leaves the config component: a ConfigNode is a plain tree.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "conisim/core/error.hpp"
#include "conisim/core/fields.hpp"

namespace conisim {

struct ConfigEntry;  // a map entry (key, value); a pair<string, ConfigNode> would need ConfigNode complete here

/// One YAML value and where it is written.
struct ConfigNode {
  enum class Type { null, scalar, sequence, map };
  Type type = Type::null;
  std::string scalar;
  std::vector<ConfigNode> items;     // sequence
  std::vector<ConfigEntry> entries;  // map, in file order
  SourceMark mark;                   // where the value starts (its key's mark for a null value)
  SourceMark key_mark;               // where its key is, for map values

  const ConfigNode* find(const std::string& key) const;
  ConfigNode* find(const std::string& key);
  const char* type_name() const;  // "a scalar", "a list", ... (for messages)
};
struct ConfigEntry {
  ConfigEntry(std::string k, ConfigNode v) : first(std::move(k)), second(std::move(v)) {}
  std::string first;
  ConfigNode second;
};

/// Parses YAML text; `file` names it in marks. ConfigError malformed_yaml (located) for bad YAML,
/// a duplicate key or a key that is not a plain name.
ConfigNode parse_config_yaml(const std::string& text, const std::string& file);
/// Reads and parses a file; ConfigError missing_file "cannot read the <what>" when it cannot be read.
ConfigNode read_config_file(const std::filesystem::path& file, const std::string& what);

/// The value as YAML writes it in flow style: "coni_oa", "100", "[1, 0, 0.5]" (yaml-cpp's emitter,
/// so an override made from it reads back as the value).
std::string flow_yaml(const ConfigNode& n);

/// Reads `n` (at key path `path`) into `field` as the scenario loader reads a field of that type,
/// checking the range: ConfigError wrong_type / out_of_range at the value, with the loader's
/// messages. Defined for double, bool, std::string, int, std::int64_t and std::uint64_t.
template <class T> void read_config_value(const ConfigNode& n, const std::string& path, T& field,
                                          const char* unit = "-", const Check& check = Check::any());

/// The index of n's label in `labels` (what read_config_enum uses).
std::size_t read_config_label(const ConfigNode& n, const std::string& path, const std::vector<std::string>& labels);
/// Reads an enum by its label (`enum_labels(E)`); an unknown one is out_of_range with a suggestion.
template <class E> E read_config_enum(const ConfigNode& n, const std::string& path) {
  std::vector<std::string> labels;
  for (const auto& item : enum_labels(E{})) labels.emplace_back(item.label);
  const std::size_t i = read_config_label(n, path, labels);
  return enum_labels(E{})[i].value;
}

/// Every key of the mapping `map` must be in `allowed`; else ConfigError unknown_key at that key
/// (its path: prefix + key), with the loader's suggestion. `map` must be a mapping.
void check_config_keys(const ConfigNode& map, const std::string& prefix, const std::vector<std::string>& allowed);

/// ConfigError wrong_type at `n`: "expected <expected>, got <what n is>".
[[noreturn]] void config_type_error(const ConfigNode& n, const std::string& path, const std::string& expected);

}  // namespace conisim
