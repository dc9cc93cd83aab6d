#pragma once
// A small streaming JSON writer (RFC 8259): objects, arrays, keys, escaped strings, numbers.
// Commas and nesting are the writer's job, so a caller cannot emit `{"a":1"b":2}`; non-finite
// numbers, which JSON cannot spell, are written as `null`.
#include <concepts>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace conisim::io {

/// How a double is printed.
struct JsonNumberFormat {
  /// 0: the shortest text that reads back as the same double (std::to_chars, full round-trip
  /// precision). N > 0: N significant digits exactly as printf's "%.Ng" and an ostream at
  /// precision N print them (for output that must stay byte-for-byte what it was).
  int significant_digits = 0;
};

/// The body of a JSON string for s (without the quotes): `"` and `\` escaped, \n and \t as
/// such, every other control character below 0x20 as \u00XX; other bytes (UTF-8) pass as they are.
std::string json_escape(std::string_view s);

/// x as a JSON number in `format`, or "null" when x is NaN or infinite.
std::string json_number(double x, JsonNumberFormat format = {});

/// Writes one JSON value to a stream. Every begin_* needs its end_*; inside an object each value
/// follows a key(). Misuse (a value without a key in an object, a key in an array, an unbalanced
/// end) throws std::logic_error: it is a bug in the caller, not bad input.
class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out, JsonNumberFormat format = {});

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view name);

  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(double x);
  JsonWriter& value(bool b);
  template <std::integral T>
  requires(!std::same_as<T, bool>) JsonWriter& value(T n) {
    return integer(std::is_signed_v<T> ? std::to_string(static_cast<std::int64_t>(n))
                                       : std::to_string(static_cast<std::uint64_t>(n)));
  }
  JsonWriter& null();

  /// key(name).value(v): one member of the current object.
  template <class T> JsonWriter& field(std::string_view name, const T& v) { return key(name).value(v); }

  /// True once the top-level value is complete.
  bool done() const { return stack_.empty() && wrote_top_; }

 private:
  struct Level {
    bool array;
    bool first = true;
  };
  void before_value();
  JsonWriter& integer(const std::string& digits);

  std::ostream& out_;
  JsonNumberFormat format_;
  std::vector<Level> stack_;
  bool after_key_ = false;
  bool wrote_top_ = false;
};

}  // namespace conisim::io
