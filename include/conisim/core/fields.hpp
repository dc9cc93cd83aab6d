#pragma once
// Field descriptions for configuration structs, free of any YAML. A configurable struct lists its
// fields once in `template <class A> void visit(A& a)`, calling a(key, field, unit, check) for each;
// the config component walks that list to read YAML, to write the resolved configuration, and to
// print the reference, so a key, its unit and its range are stated in exactly one place (the same
// idea as Drake's Serialize(Archive*) for its YAML loader).
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace conisim {

/// A closed or open interval a scalar (or every element of a vector) must lie in.
struct Check {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Check any() { return {}; }
  static Check positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Check non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Check at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Check closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Check probability() { return {0.0, 1.0, false, false}; }

  bool ok(double x) const {
    if (std::isnan(x)) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
  bool unbounded() const { return std::isinf(lo) && std::isinf(hi); }
  /// "> 0", ">= 500", "in [0, 1]", or "finite".
  std::string describe() const;
};

/// A number as people write it in messages: "300", "0.5", "1e-06".
inline std::string format_number(double x) {
  std::ostringstream o;
  o.precision(10);
  o << x;
  return o.str();
}

/// Label table of an enum; each enum used in config or output declares
/// `std::span<const EnumLabel<E>> enum_labels(E)` next to itself (found by ADL).
template <class E> struct EnumLabel {
  E value;
  const char* label;
};

template <class E> const char* to_string(E e) {
  for (const auto& item : enum_labels(E{}))
    if (item.value == e) return item.label;
  return "?";
}

/// Bad content in a data file the configuration points at (OctoMap, scan pattern, point cloud):
/// the message names the file and the line or byte offset. The CLI reports it with status 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Thrown by a struct's validate() for a cross-field violation. `key` is the offending field's
/// path relative to the struct being validated ("rate_loop.rate_hz"); the loader prefixes the
/// section and adds the file and line where that key was set.
struct ValidationError : std::runtime_error {
  ValidationError(std::string key_path, const std::string& message)
      : std::runtime_error(message), key(std::move(key_path)) {}
  std::string key;
};

}  // namespace conisim
