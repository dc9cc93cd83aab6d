#include "conisim/io/json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

namespace conisim::io {

std::string json_escape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o;
}

std::string json_number(double x, JsonNumberFormat format) {
  if (!std::isfinite(x)) return "null";
  char buf[64];
  if (format.significant_digits > 0) {
    // What `std::ostream << x` prints at this precision: num_put's default float format is %g.
    const int n = std::snprintf(buf, sizeof buf, "%.*g", format.significant_digits, x);
    return std::string(buf, static_cast<std::size_t>(n));
  }
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

JsonWriter::JsonWriter(std::ostream& out, JsonNumberFormat format) : out_(out), format_(format) {}

void JsonWriter::before_value() {
  if (stack_.empty()) {
    if (wrote_top_) throw std::logic_error("JsonWriter: a second top-level value");
    wrote_top_ = true;
    return;
  }
  Level& l = stack_.back();
  if (l.array) {
    if (!l.first) out_ << ',';
    l.first = false;
  } else {
    if (!after_key_) throw std::logic_error("JsonWriter: a value in an object needs a key first");
    after_key_ = false;
  }
}

JsonWriter& JsonWriter::key(std::string_view name) {
  if (stack_.empty() || stack_.back().array || after_key_)
    throw std::logic_error("JsonWriter: a key outside an object");
  Level& l = stack_.back();
  if (!l.first) out_ << ',';
  l.first = false;
  out_ << '"' << json_escape(name) << "\":";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ << '{';
  stack_.push_back({false});
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  if (stack_.empty() || stack_.back().array || after_key_) throw std::logic_error("JsonWriter: unbalanced end_object");
  stack_.pop_back();
  out_ << '}';
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_ << '[';
  stack_.push_back({true});
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  if (stack_.empty() || !stack_.back().array) throw std::logic_error("JsonWriter: unbalanced end_array");
  stack_.pop_back();
  out_ << ']';
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
  before_value();
  out_ << '"' << json_escape(s) << '"';
  return *this;
}

JsonWriter& JsonWriter::value(double x) {
  before_value();
  out_ << json_number(x, format_);
  return *this;
}

JsonWriter& JsonWriter::value(bool b) {
  before_value();
  out_ << (b ? "true" : "false");
  return *this;
}

JsonWriter& JsonWriter::null() {
  before_value();
  out_ << "null";
  return *this;
}

JsonWriter& JsonWriter::integer(const std::string& digits) {
  before_value();
  out_ << digits;
  return *this;
}

}  // namespace conisim::io
