#pragma once
// Reading rows of three comma-separated numbers (point clouds "x,y,z", Livox scan patterns
// "time,azimuth,zenith"), header-only so any component can use it. Blank lines and lines starting
// with '#' are skipped, a first line starting with a letter is a header, CRLF is accepted, and any
// other line that is not three finite numbers is an InputError naming the file and line.
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "conisim/core/fields.hpp"

namespace conisim::io {

/// Calls on_row(const double (&v)[3], int line) for each data row. `what` names the file's kind
/// in messages ("point-cloud file"), `expected` the row layout ("'x,y,z'").
template <class F> void for_each_csv_row3(const std::filesystem::path& file, const char* what, const char* expected,
                                          bool extra_columns_ok, F&& on_row) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open " + what);
  std::string line;
  int lineno = 0;
  auto skip_blanks = [](const char*& p, const char* end) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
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
                       line.substr(0, 80) + "'");
    }
    on_row(v, lineno);
  }
}

}  // namespace conisim::io
