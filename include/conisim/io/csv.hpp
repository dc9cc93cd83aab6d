#pragma once
// Reading rows of three comma-separated numbers (point clouds "x,y,z", Livox scan patterns
// "time,azimuth,zenith"), header-only so any component can use it. Blank lines and lines starting
// with '#' are skipped, a first line starting with a letter is a header, CRLF and a leading BOM are
// accepted, and any other line that is not three finite numbers is an InputError naming the file
// and line (quoting at most 60 characters of it, invisible ones escaped).
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "conisim/core/fields.hpp"
#include "conisim/core/input_file.hpp"

namespace conisim::io {

/// Calls on_row(const double (&v)[3], int line) for each data row. `what` names the file's kind
/// in messages ("point-cloud file"), `expected` the row layout ("'x,y,z'").
/// The file must be a regular file of at most `max_bytes` (core/input_file.hpp). A UTF-8
/// byte-order mark at the start is skipped; a bare carriage return (old Mac line ends, which would
/// read as one line) is refused at its line.
template <class F> void for_each_csv_row3(const std::filesystem::path& file, const char* what, const char* expected,
                                          bool extra_columns_ok, std::uintmax_t max_bytes, F&& on_row) {
  require_input_file(file, what, max_bytes);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open " + what);
  std::string line;
  int lineno = 0;
  auto skip_blanks = [](const char*& p, const char* end) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find('\r') != std::string::npos)
      throw InputError(file.string() + ":" + std::to_string(lineno) +
                       ": a line ends in a bare carriage return (\\r, old Mac line ends); use LF or CRLF");
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const char* p = line.data();
    const char* end = p + line.size();
    double v[3];
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      skip_blanks(p, end);
      if (p < end && *p == '+') ++p;
      const auto r = std::from_chars(p, end, v[k]);
      ok = r.ec == std::errc() && std::isfinite(v[k]);
      p = r.ptr;
      skip_blanks(p, end);
      if (ok && k < 2) ok = p < end && *p++ == ',';
    }
    if (ok && extra_columns_ok && p < end && *p == ',') p = end;
    if (!ok || p != end) {
      if (lineno == 1 && std::isalpha(static_cast<unsigned char>(line[first]))) continue;  // a header line
      throw InputError(file.string() + ":" + std::to_string(lineno) + ": expected " + expected + ", got '" +
                       printable(line) + "'");
    }
    on_row(v, lineno);
  }
}

}  // namespace conisim::io
