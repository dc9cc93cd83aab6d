#include "conisim/core/error.hpp"

namespace conisim {

std::string SourceMark::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

namespace {
std::string format_error(const SourceMark& mark, const std::string& key, const std::string& message) {
  std::string s = mark.str();
  if (!key.empty()) s += (s.empty() ? "" : ": ") + key;
  return s + ": " + message;
}
}  // namespace

ConfigError::ConfigError(Kind kind, SourceMark mark, std::string key_path, const std::string& message)
    : std::runtime_error(format_error(mark, key_path, message)),
      kind_(kind),
      mark_(std::move(mark)),
      key_(std::move(key_path)),
      message_(message) {}

const char* to_string(ConfigError::Kind kind) {
  switch (kind) {
    case ConfigError::Kind::malformed_yaml:
      return "malformed_yaml";
    case ConfigError::Kind::missing_file:
      return "missing_file";
    case ConfigError::Kind::unknown_key:
      return "unknown_key";
    case ConfigError::Kind::wrong_type:
      return "wrong_type";
    case ConfigError::Kind::out_of_range:
      return "out_of_range";
    case ConfigError::Kind::invalid:
      return "invalid";
  }
  return "?";
}

}  // namespace conisim
