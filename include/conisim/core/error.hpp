#pragma once
#include <stdexcept>
#include <string>

namespace conisim {

/// Where a configuration value came from: a file (1-based line and column), or a --set override.
struct SourceMark {
  std::string file;         // path as given, "<embedded>/...", or "--set #k"
  int line = 0;             // 1-based; 0 when unknown
  int column = 0;           // 1-based; 0 when unknown
  std::string str() const;  // "file:line:col" (or just "file")
};

/// Bad configuration input, detected at load time. The CLI prints what() and exits with status 2.
/// Format: "<file>:<line>:<col>: <key.path>: <message>".
class ConfigError : public std::runtime_error {
 public:
  enum class Kind { malformed_yaml, missing_file, unknown_key, wrong_type, out_of_range, invalid };
  ConfigError(Kind kind, SourceMark mark, std::string key_path, const std::string& message);
  Kind kind() const { return kind_; }
  const SourceMark& mark() const { return mark_; }
  const std::string& key_path() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  Kind kind_;
  SourceMark mark_;
  std::string key_;
  std::string message_;
};

const char* to_string(ConfigError::Kind kind);

}  // namespace conisim
