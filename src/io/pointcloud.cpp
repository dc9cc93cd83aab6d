#include "conisim/io/pointcloud.hpp"

#include "conisim/io/csv.hpp"
#include "conisim/io/output_file.hpp"

#include "conisim/core/fields.hpp"
#include "conisim/core/input_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace conisim::io {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& f, const std::string& where, const std::string& what) {
  throw InputError(f.string() + ":" + where + ": " + what);
}

bool parse_float(const char*& p, const char* end, double* out) {
  while (p < end && (*p == ' ' || *p == '\t')) ++p;
  if (p < end && *p == '+') ++p;
  const auto r = std::from_chars(p, end, *out);
  if (r.ec != std::errc()) return false;
  p = r.ptr;
  return true;
}

}  // namespace

void write_pcd(const fs::path& file, const std::vector<Eigen::Vector3f>& points, bool binary) {
  write_file_atomically(file, [&](std::ostream& out) {
    out << "# .PCD v0.7 - Point Cloud Data file format (written by conisim)\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
        << "TYPE F F F\nCOUNT 1 1 1\nWIDTH " << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
        << points.size() << "\nDATA " << (binary ? "binary" : "ascii") << "\n";
    if (binary) {
      for (const auto& p : points) out.write(reinterpret_cast<const char*>(p.data()), 3 * sizeof(float));
    } else {
      out.precision(9);
      for (const auto& p : points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
  });
}

std::vector<Eigen::Vector3f> read_pcd(const fs::path& file) {
  require_input_file(file, "point-cloud file", kMaxPointCloudFileBytes);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open point-cloud file");
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  long long points = -1, width = -1, height = 1;
  std::string data, line;
  int lineno = 0;
  while (data.empty() && std::getline(in, line)) {
    ++lineno;
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find('\r') != std::string::npos)
      fail(file, std::to_string(lineno),
           "a line ends in a bare carriage return (\\r, old Mac line ends); use LF or CRLF");
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    const std::string where = std::to_string(lineno);
    if (key == "VERSION") continue;
    if (key == "FIELDS") {
      for (std::string f; ls >> f;) {
        if (std::find(fields.begin(), fields.end(), f) != fields.end())
          fail(file, where, "FIELDS names '" + printable(f) + "' twice: which column is it?");
        fields.push_back(f);
      }
    } else if (key == "SIZE") {
      for (int s; ls >> s;) sizes.push_back(s);
    } else if (key == "TYPE") {
      for (std::string t; ls >> t;) types.push_back(t.empty() ? '?' : t[0]);
    } else if (key == "COUNT") {
      for (int c; ls >> c;) counts.push_back(c);
    } else if (key == "WIDTH") {
      if (!(ls >> width) || width < 0) fail(file, where, "WIDTH needs a non-negative integer");
    } else if (key == "HEIGHT") {
      if (!(ls >> height) || height < 0) fail(file, where, "HEIGHT needs a non-negative integer");
    } else if (key == "VIEWPOINT") {
      continue;
    } else if (key == "POINTS") {
      if (!(ls >> points) || points < 0) fail(file, where, "POINTS needs a non-negative integer");
    } else if (key == "DATA") {
      ls >> data;
      if (data != "ascii" && data != "binary")
        fail(file, where,
             "DATA '" + data + "' is not supported (expected ascii or binary; binary_compressed is not read)");
    } else {
      fail(file, where, "unknown PCD header line '" + printable(line) + "'");
    }
  }
  if (data.empty()) fail(file, std::to_string(lineno), "no DATA line: not a PCD file");
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size())
    fail(file, std::to_string(lineno), "FIELDS, SIZE and TYPE must list the same number of entries");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) fail(file, std::to_string(lineno), "COUNT must list one entry per field");
  for (const int c : counts)
    if (c < 1 || c > 4096) fail(file, std::to_string(lineno), "COUNT entries must be between 1 and 4096");
  if (points < 0) {
    if (width < 0 || height < 0 || (height > 0 && width > (1LL << 40) / height))
      fail(file, std::to_string(lineno), "no POINTS line, and WIDTH x HEIGHT is missing or too large");
    points = width * height;
  }
  int ix = -1, iy = -1, iz = -1, values = 0;
  std::vector<int> offset(fields.size());
  int stride = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i] == "x") ix = values;
    if (fields[i] == "y") iy = values;
    if (fields[i] == "z") iz = values;
    offset[i] = stride;
    stride += sizes[i] * counts[i];
    values += counts[i];
    const char t = types[i];
    const int s = sizes[i];
    if (!((t == 'F' && (s == 4 || s == 8)) || ((t == 'I' || t == 'U') && (s == 1 || s == 2 || s == 4 || s == 8))))
      fail(file, std::to_string(lineno), "field '" + fields[i] + "' has unsupported TYPE/SIZE");
  }
  if (ix < 0 || iy < 0 || iz < 0) fail(file, std::to_string(lineno), "FIELDS must include x, y and z");
  // Reserve no more than the bytes after the header can hold (ASCII: at least a digit and a
  // separator per value): a hostile POINTS never becomes a huge allocation, and a short file is
  // still reported where its data ends.
  long long fits = points;
  {
    const std::streamoff here = in.tellg();
    in.seekg(0, std::ios::end);
    const long long rest = static_cast<long long>(in.tellg() - here);
    in.seekg(here);
    const long long per_point = data == "ascii" ? 2LL * values : static_cast<long long>(stride);
    if (per_point > 0) fits = std::min(points, rest / per_point);
  }
  std::vector<Eigen::Vector3f> out;
  out.reserve(static_cast<std::size_t>(std::max(0LL, fits)));
  if (data == "ascii") {
    for (long long n = 0; n < points; ++n) {
      if (!std::getline(in, line))
        fail(file, std::to_string(lineno + 1),
             "expected " + std::to_string(points) + " points, file ends after " + std::to_string(n));
      ++lineno;
      const char* p = line.data();
      const char* end = p + line.size();
      double v[3] = {0, 0, 0};
      for (int k = 0; k < values; ++k) {
        double x;
        if (!parse_float(p, end, &x))
          fail(file, std::to_string(lineno), "expected " + std::to_string(values) + " numbers per point");
        if (k == ix) v[0] = x;
        if (k == iy) v[1] = x;
        if (k == iz) v[2] = x;
      }
      out.emplace_back(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
    }
  } else {
    const std::streamoff start = in.tellg();
    std::vector<char> buf(static_cast<std::size_t>(stride));
    auto field_of_value = [&](int value) {
      int acc = 0;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (value < acc + counts[i]) return std::pair<int, int>(static_cast<int>(i), value - acc);
        acc += counts[i];
      }
      return std::pair<int, int>(-1, 0);
    };
    const auto fx = field_of_value(ix), fy = field_of_value(iy), fz = field_of_value(iz);
    auto read_value = [&](std::pair<int, int> f) -> double {
      const char* p = buf.data() + offset[f.first] + f.second * sizes[f.first];
      const char t = types[f.first];
      switch (sizes[f.first]) {
        case 4:
          if (t == 'F') {
            float v;
            std::memcpy(&v, p, 4);
            return v;
          }
          if (t == 'I') {
            std::int32_t v;
            std::memcpy(&v, p, 4);
            return v;
          }
          {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
          }
        case 8:
          if (t == 'F') {
            double v;
            std::memcpy(&v, p, 8);
            return v;
          }
          if (t == 'I') {
            std::int64_t v;
            std::memcpy(&v, p, 8);
            return static_cast<double>(v);
          }
          {
            std::uint64_t v;
            std::memcpy(&v, p, 8);
            return static_cast<double>(v);
          }
        case 2:
          if (t == 'I') {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return v;
          }
          {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
          }
        default:
          if (t == 'I') return static_cast<std::int8_t>(*p);
          return static_cast<std::uint8_t>(*p);
      }
    };
    for (long long n = 0; n < points; ++n) {
      if (!in.read(buf.data(), stride))
        fail(file, "byte " + std::to_string(start + n * stride),
             "binary data ends after " + std::to_string(n) + " of " + std::to_string(points) + " points");
      out.emplace_back(static_cast<float>(read_value(fx)), static_cast<float>(read_value(fy)),
                       static_cast<float>(read_value(fz)));
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!out[i].allFinite()) fail(file, "point " + std::to_string(i), "non-finite coordinate");
  return out;
}

std::vector<Eigen::Vector3f> read_xyz_csv(const fs::path& file) {
  std::vector<Eigen::Vector3f> out;
  for_each_csv_row3(file, "point-cloud file", "'x,y,z' numbers", true, kMaxPointCloudFileBytes,
                    [&](const double(&v)[3], int line) {
                      // Points are floats: a finite double beyond float's range would become Inf (found by tests/fuzz).
                      for (const double x : v)
                        if (std::abs(x) > static_cast<double>(std::numeric_limits<float>::max()))
                          fail(file, std::to_string(line),
                               "coordinate " + std::to_string(x) + " is beyond the float range of a point");
                      out.emplace_back(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
                    });
  return out;
}

}  // namespace conisim::io
