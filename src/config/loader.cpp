// YAML -> Scenario. The only translation unit family that sees yaml-cpp: files are parsed into a
// small tree that remembers where every key and value came from (file, line, column), includes
// and overrides are merged on that tree, and a visitor walks the Scenario's field lists to read it.
#include "conisim/config/loader.hpp"

#include "conisim/config/document.hpp"
#include "conisim/core/field_visitor.hpp"
#include "conisim/core/input_file.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

namespace conisim {
namespace fs = std::filesystem;

const ConfigNode* ConfigNode::find(const std::string& key) const {
  for (const auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}
ConfigNode* ConfigNode::find(const std::string& key) {
  for (auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}
const char* ConfigNode::type_name() const {
  switch (type) {
    case Type::null:
      return "nothing (null)";
    case Type::scalar:
      return "a scalar";
    case Type::sequence:
      return "a list";
    case Type::map:
      return "a mapping";
  }
  return "?";
}

namespace {

using Kind = ConfigError::Kind;

// ---------------------------------------------------------------------------------------------
// The tree (include/conisim/config/document.hpp): files are parsed into ConfigNodes.
using Node = ConfigNode;

SourceMark mark_of(const YAML::Mark& m, const std::string& file, int line_offset = 0, int col_offset = 0) {
  if (m.is_null()) return {file, 0, 0};
  return {file, m.line + 1 + line_offset, m.column + 1 + col_offset};
}

/// Limits on one YAML document as conisim expands it (docs/robustness.md, "Inputs are bounded"):
/// yaml-cpp shares an aliased node, but the tree below expands every alias, so "billion laughs"
/// (aliases of aliases) would take memory exponential in the file's size. A document without
/// aliases has fewer values than bytes, so the budget is 100,000 values more than its bytes: a
/// large primitives dump loads, an expansion is refused after at most that much work.
constexpr std::size_t kYamlNodesBeyondBytes = 100'000;
constexpr int kMaxYamlDepth = 64;

struct ConvertBudget {
  std::size_t nodes = 0;
  std::size_t limit = kYamlNodesBeyondBytes;
};

Node convert(const YAML::Node& y, const std::string& file, int col_offset, ConvertBudget& budget, int depth) {
  Node n;
  n.mark = mark_of(y.Mark(), file, 0, col_offset);
  if (++budget.nodes > budget.limit)
    throw ConfigError(Kind::malformed_yaml, n.mark, "",
                      "the document expands to more than " + std::to_string(budget.limit) +
                          " values, more than its bytes allow without aliases; conisim refuses it");
  if (depth > kMaxYamlDepth)
    throw ConfigError(Kind::malformed_yaml, n.mark, "",
                      "values nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      n.type = Node::Type::null;
      break;
    case YAML::NodeType::Scalar:
      n.type = Node::Type::scalar;
      n.scalar = y.Scalar();
      break;
    case YAML::NodeType::Sequence:
      n.type = Node::Type::sequence;
      for (const auto& item : y) n.items.push_back(convert(item, file, col_offset, budget, depth + 1));
      break;
    case YAML::NodeType::Map:
      n.type = Node::Type::map;
      for (const auto& kv : y) {
        const SourceMark km = mark_of(kv.first.Mark(), file, 0, col_offset);
        if (!kv.first.IsScalar()) throw ConfigError(Kind::malformed_yaml, km, "", "mapping keys must be plain names");
        const std::string key = kv.first.Scalar();
        if (n.find(key)) throw ConfigError(Kind::malformed_yaml, km, key, "duplicate key");
        Node child = convert(kv.second, file, col_offset, budget, depth + 1);
        child.key_mark = km;
        if (child.mark.line == 0) child.mark = km;  // a null value has no mark of its own
        n.entries.emplace_back(key, std::move(child));
      }
      break;
  }
  return n;
}

/// Line ends: LF or CRLF. A CR alone (old Mac line ends) would make yaml-cpp and a reader disagree
/// on lines; a NUL is no text; a byte-order mark past the start is two files pasted together.
void check_text(const std::string& text, const std::string& file) {
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))
      throw ConfigError(Kind::malformed_yaml, {file, line, 1}, "",
                        "a line ends in a bare carriage return (\\r, old Mac line ends); use LF or CRLF");
    if (text[i] == '\0')
      throw ConfigError(Kind::malformed_yaml, {file, line, 1}, "", "a NUL byte (\\x00): not a text file");
    if (i > 0 && text.compare(i, 3, "\xEF\xBB\xBF") == 0)
      throw ConfigError(Kind::malformed_yaml, {file, line, 1}, "",
                        "a byte-order mark (\\xef\\xbb\\xbf) inside the file: two files pasted together?");
  }
}

/// Where each document of a stream starts, up to the second. yaml-cpp 0.7's own LoadAll never
/// returns on a token no value can start with at the top level (a stray ',' before anything
/// else): its parser reports an empty document there without consuming the token, again and
/// again, until memory runs out (the scenario and campaign fuzzers found it). Counting with
/// the event interface and stopping at the third document bounds that; two starts at one place
/// tell the stuck parser from a real second document.
class DocumentStarts final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

Node parse_yaml(const std::string& text, const std::string& file) {
  check_text(text, file);
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts docs;
    while (docs.starts.size() < 3 && parser.HandleNextDocument(docs)) {
    }
    for (std::size_t i = 0; i + 1 < docs.starts.size(); ++i) {
      const YAML::Mark& at = docs.starts[i];
      if (at.pos != docs.starts[i + 1].pos) continue;
      const std::string token = at.pos >= 0 && static_cast<std::size_t>(at.pos) < text.size()
                                    ? "'" + printable(text.substr(static_cast<std::size_t>(at.pos), 1)) + "'"
                                    : "this token";
      throw ConfigError(Kind::malformed_yaml, mark_of(at, file), "",
                        "malformed YAML: " + token + " where no value can start");
    }
    if (docs.starts.size() > 1)
      throw ConfigError(Kind::malformed_yaml, mark_of(docs.starts[1], file), "",
                        "a second YAML document ('---'): conisim reads one document per file");
    if (docs.starts.empty()) return Node{};
    ConvertBudget budget;
    budget.limit = kYamlNodesBeyondBytes + text.size();
    return convert(YAML::Load(text), file, 0, budget, 0);
  } catch (const YAML::Exception& e) {  // ParserException and the representation errors alike
    throw ConfigError(Kind::malformed_yaml, mark_of(e.mark, file), "", "malformed YAML: " + e.msg);
  }
}

void merge(Node& base, Node over) {
  if (base.type == Node::Type::map && over.type == Node::Type::map) {
    for (auto& [k, v] : over.entries) {
      if (Node* b = base.find(k))
        merge(*b, std::move(v));
      else
        base.entries.emplace_back(k, std::move(v));
    }
    return;
  }
  base = std::move(over);  // scalars and lists are replaced whole
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (c.find(word) == 0 || word.find(c) == 0) d = std::min<std::size_t>(d, 1);  // prefix either way
    if (d < best_d) best_d = d, best = c;
  }
  std::string s;
  if (!best.empty() && best_d <= std::max<std::size_t>(2, word.size() / 3)) s = "did you mean '" + best + "'? ";
  std::string list;
  for (const auto& c : candidates) list += (list.empty() ? "" : ", ") + c;
  return s + "(expected one of: " + list + ")";
}

// ---------------------------------------------------------------------------------------------
// Reading values.
struct ReadContext {
  std::map<std::string, SourceMark> marks;  // key path -> where its value was set
};

std::string describe_value(const Node& n) {
  if (n.type == Node::Type::scalar) return "'" + n.scalar + "'";
  return n.type_name();
}

[[noreturn]] void type_error(const Node& n, const std::string& path, const std::string& expected) {
  throw ConfigError(Kind::wrong_type, n.mark, path, "expected " + expected + ", got " + describe_value(n));
}

std::string with_unit(const std::string& what, const char* unit) {
  if (!unit || !*unit || std::string(unit) == "-") return what;
  return what + " (" + unit + ")";
}

bool parse_number(const std::string& s0, double* out) {
  std::string s = s0;
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty()) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), *out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

double read_number(const Node& n, const std::string& path, const char* unit, const Check& check) {
  double x = 0.0;
  const std::string expected =
      with_unit("a number" + (check.unbounded() ? std::string() : " " + check.describe()), unit);
  if (n.type != Node::Type::scalar || !parse_number(n.scalar, &x)) type_error(n, path, expected);
  if (!std::isfinite(x))
    throw ConfigError(Kind::out_of_range, n.mark, path, "expected a finite number, got " + n.scalar);
  if (!check.ok(x))
    throw ConfigError(Kind::out_of_range, n.mark, path, "value " + n.scalar + " is out of range: expected " + expected);
  return x;
}

std::size_t label_index(const Node& n, const std::string& path, const std::vector<std::string>& labels) {
  if (n.type != Node::Type::scalar) type_error(n, path, "one of: " + did_you_mean("", labels));
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (n.scalar == labels[i]) return i;
  throw ConfigError(Kind::out_of_range, n.mark, path,
                    "unknown value '" + n.scalar + "': " + did_you_mean(n.scalar, labels));
}

template <class T> struct is_eigen_fixed_vector : std::false_type {};
template <int R> struct is_eigen_fixed_vector<Eigen::Matrix<double, R, 1>> : std::bool_constant<(R > 0)> {};

template <class T>
void read_value(const Node& n, const std::string& path, T& field, const char* unit, const Check& check) {
  if constexpr (std::is_same_v<T, double>) {
    field = read_number(n, path, unit, check);
  } else if constexpr (std::is_same_v<T, bool>) {
    static const std::set<std::string> yes{"true", "True", "TRUE"}, no{"false", "False", "FALSE"};
    if (n.type == Node::Type::scalar && yes.count(n.scalar))
      field = true;
    else if (n.type == Node::Type::scalar && no.count(n.scalar))
      field = false;
    else
      type_error(n, path, "true or false");
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (n.type != Node::Type::scalar) type_error(n, path, "a string");
    field = n.scalar;
  } else if constexpr (std::is_integral_v<T>) {
    T x{};
    std::string s = n.scalar;
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    const auto res = std::from_chars(s.data(), s.data() + s.size(), x);
    if (n.type != Node::Type::scalar || s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size())
      type_error(n, path, std::is_signed_v<T> ? "an integer" : "a non-negative integer");
    if (!check.ok(static_cast<double>(x)))
      throw ConfigError(Kind::out_of_range, n.mark, path,
                        "value " + n.scalar + " is out of range: expected " + check.describe());
    field = x;
  } else if constexpr (std::is_enum_v<T>) {
    std::vector<std::string> labels;
    for (const auto& item : enum_labels(T{})) labels.emplace_back(item.label);
    field = enum_labels(T{})[label_index(n, path, labels)].value;
  } else if constexpr (std::is_same_v<T, LabelField>) {
    field.index = label_index(n, path, field.labels);
  } else if constexpr (std::is_same_v<T, ScalarMap>) {
    field.entries.clear();
    if (n.type == Node::Type::null) return;  // "params:" with nothing below: none
    if (n.type != Node::Type::map) type_error(n, path, "a mapping of names to numbers, booleans or strings");
    for (const auto& [k, v] : n.entries) {
      if (v.type != Node::Type::scalar) type_error(v, path + "." + k, "a number, a boolean or a string");
      field.entries.emplace_back(k, v.scalar);
    }
  } else if constexpr (std::is_same_v<T, FixedVectorRef>) {
    const std::string expected = with_unit("a list of " + std::to_string(field.size) + " numbers", unit);
    if (n.type != Node::Type::sequence || static_cast<int>(n.items.size()) != field.size) type_error(n, path, expected);
    for (int i = 0; i < field.size; ++i)
      field.data[i] =
          read_number(n.items[static_cast<std::size_t>(i)], path + "[" + std::to_string(i) + "]", unit, check);
  } else if constexpr (is_eigen_fixed_vector<T>::value) {
    const int size = static_cast<int>(T::RowsAtCompileTime);
    const std::string expected = with_unit("a list of " + std::to_string(size) + " numbers", unit);
    if (n.type != Node::Type::sequence || static_cast<int>(n.items.size()) != size) type_error(n, path, expected);
    for (int i = 0; i < size; ++i)
      field[i] = read_number(n.items[i], path + "[" + std::to_string(i) + "]", unit, check);
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    if (n.type != Node::Type::sequence) type_error(n, path, with_unit("a list of numbers", unit));
    field.clear();
    for (std::size_t i = 0; i < n.items.size(); ++i)
      field.push_back(read_number(n.items[i], path + "[" + std::to_string(i) + "]", unit, check));
  } else if constexpr (std::is_same_v<T, std::vector<std::vector<double>>>) {
    if (n.type != Node::Type::sequence) type_error(n, path, "a list of rows " + std::string(unit));
    field.clear();
    for (std::size_t i = 0; i < n.items.size(); ++i) {
      std::vector<double> row;
      read_value(n.items[i], path + "[" + std::to_string(i) + "]", row, "", check);
      field.push_back(std::move(row));
    }
  } else {
    static_assert(sizeof(T) == 0, "unsupported configuration field type");
  }
}

class Reader {
 public:
  Reader(const Node* map, std::string prefix, ReadContext& ctx) : map_(map), prefix_(std::move(prefix)), ctx_(ctx) {}

  template <class T> void operator()(const char* key, T& field, const char* unit, const Check& check) {
    known_.emplace_back(key);
    if (const Node* n = lookup(key)) {
      ctx_.marks[path(key)] = n->mark;
      for (std::size_t i = 0; i < n->items.size(); ++i)
        ctx_.marks[path(key) + "[" + std::to_string(i) + "]"] = n->items[i].mark;
      read_value(*n, path(key), field, unit, check);
    }
  }
  template <class T> void operator()(const char* key, T& section) {
    known_.emplace_back(key);
    const Node* n = lookup(key);
    if (n) {
      ctx_.marks[path(key)] = n->mark;
      if (n->type == Node::Type::null)
        n = nullptr;  // "section:" with nothing below = defaults
      else if (n->type != Node::Type::map)
        type_error(*n, path(key), "a mapping of keys (a section)");
    }
    Reader sub(n, path(key), ctx_);
    try {
      section.visit(sub);
    } catch (const ValidationError& e) {
      // A section that checks a value while it is read (a plugin library that does not load):
      // located at that key, as validate()'s errors are.
      const std::string full = path(key) + "." + e.key;
      const auto it = ctx_.marks.find(full);
      throw ConfigError(Kind::invalid, it != ctx_.marks.end() ? it->second : (n ? n->mark : SourceMark{}), full,
                        e.what());
    }
    sub.finish();
  }
  /// Any key in the mapping that no field claimed is an error.
  void finish(const std::vector<std::string>& also_allowed = {}) const {
    if (!map_) return;
    std::vector<std::string> valid = known_;
    valid.insert(valid.end(), also_allowed.begin(), also_allowed.end());
    for (const auto& [k, v] : map_->entries)
      if (std::find(valid.begin(), valid.end(), k) == valid.end())
        throw ConfigError(Kind::unknown_key, v.key_mark, path(k), "unknown key; " + did_you_mean(k, known_));
  }

 private:
  const Node* lookup(const char* key) const { return map_ ? map_->find(key) : nullptr; }
  std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  const Node* map_;
  std::string prefix_;
  ReadContext& ctx_;
  std::vector<std::string> known_;
};

// ---------------------------------------------------------------------------------------------
// Writing the resolved configuration.
std::string format_double(double x) {
  char buf[64];
  // Shortest form that reads back exactly; plain decimals in the everyday range.
  const bool plain = x == 0.0 || (std::abs(x) >= 1e-4 && std::abs(x) < 1e15);
  const auto res = plain ? std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed)
                         : std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

class Writer {
 public:
  template <class T> void operator()(const char* key, T& field, const char* unit, const Check&) {
    std::string line = pad() + key + ": " + value(field);
    if (unit && *unit && std::string(unit) != "-") line += "  # " + std::string(unit);
    out += line + "\n";
    if constexpr (std::is_same_v<T, std::vector<std::vector<double>>>) {
      for (const auto& row : field) out += pad() + "  - " + value(row) + "\n";
    }
    if constexpr (std::is_same_v<T, ScalarMap>) {
      for (const auto& [k, v] : field.entries) out += pad() + "  " + k + ": " + quote(v) + "\n";
    }
  }
  template <class T> void operator()(const char* key, T& section) {
    out += pad() + key + ":\n";
    indent_ += 2;
    section.visit(*this);
    indent_ -= 2;
  }
  std::string out;

 private:
  std::string pad() const { return std::string(indent_, ' '); }
  template <class T> static std::string value(const T& field) {
    if constexpr (std::is_same_v<T, double>)
      return format_double(field);
    else if constexpr (std::is_same_v<T, bool>)
      return field ? "true" : "false";
    else if constexpr (std::is_same_v<T, std::string>)
      return quote(field);
    else if constexpr (std::is_integral_v<T>)
      return std::to_string(field);
    else if constexpr (std::is_enum_v<T>)
      return to_string(field);
    else if constexpr (std::is_same_v<T, LabelField>)
      return field.index < field.labels.size() ? field.labels[field.index] : "?";
    else if constexpr (std::is_same_v<T, FixedVectorRef>) {
      std::string s = "[";
      for (int i = 0; i < field.size; ++i) s += (i ? ", " : "") + format_double(field.data[i]);
      return s + "]";
    } else if constexpr (std::is_same_v<T, std::vector<std::vector<double>>>)
      return field.empty() ? "[]" : "";
    else if constexpr (std::is_same_v<T, ScalarMap>)
      return field.entries.empty() ? "{}" : "";
    else {
      std::string s = "[";
      for (int i = 0; i < static_cast<int>(field.size()); ++i) s += (i ? ", " : "") + format_double(field[i]);
      return s + "]";
    }
  }
  int indent_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Files and includes.
struct Source {
  std::string display;  // name used in messages
  std::string text;
  fs::path dir;  // base for relative includes
  bool embedded = false;
};

const std::string kEmbeddedPrefix = "<embedded>/";

const std::string* find_embedded(const std::string& name) {
  for (const auto& [k, v] : embedded_files())
    if (k == name) return &v;
  return nullptr;
}

/// A YAML file's text (core/input_file.hpp: a regular file of at most kMaxYamlFileBytes);
/// ConfigError missing_file naming the file and why it cannot be read: at `mark` (an include)
/// with "<kind> <path>: <reason>", or at the file itself with "cannot read the <kind>: <reason>".
std::string read_yaml_file(const fs::path& path, const std::string& kind, const SourceMark* mark = nullptr) {
  std::string text;
  const InputFileCheck c = try_read_input_file(path, kind.c_str(), kMaxYamlFileBytes, &text);
  if (c.problem == InputFileProblem::none) return text;
  if (mark) throw ConfigError(Kind::missing_file, *mark, "include", kind + " " + path.string() + ": " + c.reason);
  throw ConfigError(Kind::missing_file, {path.string()}, "", "cannot read the " + kind + ": " + c.reason);
}

Source resolve_include(const std::string& name, const Source& from, const SourceMark& mark,
                       const LoadOptions& options) {
  const bool is_path = name.find('/') != std::string::npos || name.ends_with(".yaml") || name.ends_with(".yml");
  std::vector<std::string> tried;
  if (from.embedded) {
    const std::string key = is_path ? (from.dir / name).lexically_normal().string() : "configs/" + name + ".yaml";
    if (const std::string* t = find_embedded(key))
      return {kEmbeddedPrefix + key, *t, fs::path(key).parent_path(), true};
    tried.push_back(kEmbeddedPrefix + key);
  } else {
    std::vector<fs::path> candidates;
    if (is_path) {
      candidates.push_back(fs::path(name).is_absolute() ? fs::path(name) : from.dir / name);
    } else {
      const std::string file = name + ".yaml";
      if (!options.configs_dir.empty()) candidates.push_back(options.configs_dir / file);
      candidates.push_back(from.dir / ".." / "configs" / file);
      candidates.push_back(from.dir / "configs" / file);
      candidates.push_back(from.dir / file);
    }
    for (const auto& c : candidates) {
      // The first candidate that exists is the one: one that exists but cannot be read (a
      // directory, a device, too large, no permission) is an error here, not skipped.
      const InputFileCheck check = check_input_file(c, "parameter set", kMaxYamlFileBytes);
      if (check.problem == InputFileProblem::not_found) {
        tried.push_back(c.lexically_normal().string());
        continue;
      }
      return {c.lexically_normal().string(), read_yaml_file(c, "parameter set", &mark), c.parent_path(), false};
    }
    if (!is_path) {
      const std::string key = "configs/" + name + ".yaml";
      if (const std::string* t = find_embedded(key)) return {kEmbeddedPrefix + key, *t, "configs", true};
      tried.push_back(kEmbeddedPrefix + key);
    }
  }
  std::string list;
  for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
  throw ConfigError(Kind::missing_file, mark, "include",
                    "parameter set '" + name + "' not found (looked for: " + list + ")");
}

Node load_tree(const Source& src, const LoadOptions& options, std::vector<std::string>& stack,
               std::vector<std::string>& sources) {
  sources.push_back(src.display);
  Node root = parse_yaml(src.text, src.display);
  if (root.type == Node::Type::null) root.type = Node::Type::map;  // an empty file
  if (root.type != Node::Type::map)
    throw ConfigError(Kind::wrong_type, root.mark, "", "a scenario or parameter set must be a mapping of sections");

  Node merged;
  merged.type = Node::Type::map;
  merged.mark = root.mark;
  auto it = std::find_if(root.entries.begin(), root.entries.end(), [](const auto& e) { return e.first == "include"; });
  if (it != root.entries.end()) {
    Node includes = std::move(it->second);
    root.entries.erase(it);
    if (includes.type == Node::Type::scalar) {
      Node item = includes;
      includes.type = Node::Type::sequence;
      includes.items = {item};
    }
    if (includes.type != Node::Type::sequence) type_error(includes, "include", "a list of parameter-set names");
    for (const Node& item : includes.items) {
      if (item.type != Node::Type::scalar) type_error(item, "include", "a parameter-set name or path");
      Source inc = resolve_include(item.scalar, src, item.mark, options);
      if (std::find(stack.begin(), stack.end(), inc.display) != stack.end())
        throw ConfigError(Kind::invalid, item.mark, "include", "include cycle through " + inc.display);
      stack.push_back(inc.display);
      merge(merged, load_tree(inc, options, stack, sources));
      stack.pop_back();
    }
  }
  merge(merged, std::move(root));
  return merged;
}

void apply_override(Node& root, const std::string& spec, int index) {
  const std::string where = "--set #" + std::to_string(index + 1) + " '" + spec + "'";
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError(Kind::invalid, {where}, "", "expected key.path=value");
  const std::string key = spec.substr(0, eq);
  Node value = parse_yaml(spec.substr(eq + 1), where);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError(Kind::invalid, {where}, key, "empty component in key path");
    parts.push_back(part);
  }
  Node* cur = &root;
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    path += (path.empty() ? "" : ".") + parts[i];
    Node* next = cur->find(parts[i]);
    if (!next) {
      Node section;
      section.type = Node::Type::map;
      section.mark = section.key_mark = {where};
      cur->entries.emplace_back(parts[i], std::move(section));
      next = &cur->entries.back().second;
    } else if (next->type == Node::Type::null) {
      next->type = Node::Type::map;
    } else if (next->type != Node::Type::map) {
      throw ConfigError(Kind::wrong_type, {where}, path, "is not a section, so '" + key + "' cannot be set");
    }
    cur = next;
  }
  auto set_marks = [&](auto& self, Node& n) -> void {
    n.mark = {where};
    n.key_mark = {where};
    for (auto& item : n.items) self(self, item);
    for (auto& [k, v] : n.entries) self(self, v);
  };
  set_marks(set_marks, value);
  if (Node* existing = cur->find(parts.back()))
    *existing = std::move(value);
  else
    cur->entries.emplace_back(parts.back(), std::move(value));
}

LoadedScenario load(const Source& src, const LoadOptions& options) {
  LoadedScenario out;
  std::vector<std::string> stack{src.display};
  Node root = load_tree(src, options, stack, out.sources);
  for (std::size_t i = 0; i < options.overrides.size(); ++i)
    apply_override(root, options.overrides[i], static_cast<int>(i));

  ReadContext ctx;
  Reader reader(&root, "", ctx);
  out.scenario.visit(reader);
  reader.finish();
  if (!root.find("name")) out.scenario.name = fs::path(src.display).stem().string();

  try {
    out.scenario.validate();
  } catch (const ValidationError& e) {
    // Point at the key itself, or at the nearest section that was set, or at the scenario file.
    std::string probe = e.key;
    SourceMark mark{src.display};
    std::string note = " (default value)";
    while (!probe.empty()) {
      if (auto it = ctx.marks.find(probe); it != ctx.marks.end()) {
        mark = it->second;
        if (probe == e.key || probe == e.key.substr(0, e.key.find('['))) note.clear();
        break;
      }
      const auto cut = probe.find_last_of(".[");
      probe = cut == std::string::npos ? "" : probe.substr(0, cut);
    }
    throw ConfigError(Kind::invalid, mark, e.key, e.what() + note);
  }
  out.resolved_yaml = dump_yaml(out.scenario);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The checked-document API (document.hpp): the same parser, readers and key check as scenarios.
ConfigNode parse_config_yaml(const std::string& text, const std::string& file) { return parse_yaml(text, file); }

ConfigNode read_config_file(const fs::path& file, const std::string& what) {
  return parse_yaml(read_yaml_file(file, what), file.string());
}

namespace {
YAML::Node to_yaml(const ConfigNode& n) {
  switch (n.type) {
    case ConfigNode::Type::null:
      return YAML::Node(YAML::NodeType::Null);
    case ConfigNode::Type::scalar:
      return YAML::Node(n.scalar);
    case ConfigNode::Type::sequence: {
      YAML::Node y(YAML::NodeType::Sequence);
      for (const auto& item : n.items) y.push_back(to_yaml(item));
      return y;
    }
    case ConfigNode::Type::map: {
      YAML::Node y(YAML::NodeType::Map);
      for (const auto& [k, v] : n.entries) y[k] = to_yaml(v);
      return y;
    }
  }
  return {};
}
}  // namespace

std::string flow_yaml(const ConfigNode& n) {
  // yaml-cpp's emitter writes a value from its content alone (a quoted scalar's style is not kept
  // by its parser either), so this is the text campaign files always gave their level overrides.
  YAML::Emitter e;
  e << YAML::Flow << to_yaml(n);
  return e.c_str();
}

template <class T>
void read_config_value(const ConfigNode& n, const std::string& path, T& field, const char* unit, const Check& check) {
  read_value(n, path, field, unit, check);
}
template void read_config_value<double>(const ConfigNode&, const std::string&, double&, const char*, const Check&);
template void read_config_value<bool>(const ConfigNode&, const std::string&, bool&, const char*, const Check&);
template void read_config_value<std::string>(const ConfigNode&, const std::string&, std::string&, const char*,
                                             const Check&);
template void read_config_value<int>(const ConfigNode&, const std::string&, int&, const char*, const Check&);
template void read_config_value<std::int64_t>(const ConfigNode&, const std::string&, std::int64_t&, const char*,
                                              const Check&);
template void read_config_value<std::uint64_t>(const ConfigNode&, const std::string&, std::uint64_t&, const char*,
                                               const Check&);

std::size_t read_config_label(const ConfigNode& n, const std::string& path, const std::vector<std::string>& labels) {
  return label_index(n, path, labels);
}

void check_config_keys(const ConfigNode& map, const std::string& prefix, const std::vector<std::string>& allowed) {
  for (const auto& [k, v] : map.entries)
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      throw ConfigError(Kind::unknown_key, v.key_mark, prefix + k, "unknown key; " + did_you_mean(k, allowed));
}

void config_type_error(const ConfigNode& n, const std::string& path, const std::string& expected) {
  type_error(n, path, expected);
}

std::string dump_yaml(const Scenario& scenario) {
  Scenario copy = scenario;
  Writer w;
  w.out = "# conisim resolved scenario: every key with its value; runs as it is.\n";
  copy.visit(w);
  return w.out;
}

LoadedScenario load_scenario(const fs::path& file, const LoadOptions& options) {
  Source src;
  src.display = file.string();
  src.text = read_yaml_file(file, "scenario file");
  src.dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  return load(src, options);
}

LoadedScenario load_scenario_text(const std::string& text, const std::string& name, const LoadOptions& options) {
  Source src{name, text, fs::path(name).parent_path().empty() ? fs::path(".") : fs::path(name).parent_path(), false};
  return load(src, options);
}

LoadedScenario load_default_scenario(const LoadOptions& options) {
  const std::string key = "scenarios/default.yaml";
  const std::string* text = find_embedded(key);
  if (!text) throw ConfigError(Kind::missing_file, {kEmbeddedPrefix + key}, "", "not built into this binary");
  return load({kEmbeddedPrefix + key, *text, "scenarios", true}, options);
}

}  // namespace conisim
