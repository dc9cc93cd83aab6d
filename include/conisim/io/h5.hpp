#pragma once
// Thin HDF5 writer and reader for conisim's output files. A file is built in memory and written
// by commit() through write_file_atomically (output_file.hpp), so a crash, a full disk or an I/O
// error never leaves a half-written file under the final name, and libhdf5 never sees a disk error.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace conisim::io {

/// Attributes every numeric dataset carries.
struct DatasetInfo {
  std::string units;  // "m", "m/s", "rad/s", "-" ...
  std::string frame;  // "W", "N", "B", "W<-B" for rotations, "" when not a geometric quantity
  std::string description;
  std::string columns;  // comma-separated column names, e.g. "x,y,z" or "w,x,y,z"
};

class H5Writer {
 public:
  explicit H5Writer(std::filesystem::path final_path);
  ~H5Writer();  // without commit(): nothing is written
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  /// Row-major rows x cols doubles at `path` ("/uav/p_WB_W"); groups are created as needed.
  /// cols == 1 writes a 1-D dataset.
  void matrix(const std::string& path, const double* data, std::size_t rows, std::size_t cols, const DatasetInfo& info);
  void text(const std::string& path, const std::string& value, const std::string& description = "");
  void strings(const std::string& path, const std::vector<std::string>& values, const std::string& description = "");
  /// Attribute on an existing group or dataset ("/" is the file root).
  void attribute(const std::string& object, const std::string& key, const std::string& value);
  void attribute(const std::string& object, const std::string& key, double value);
  void attribute(const std::string& object, const std::string& key, std::int64_t value);
  /// Copies object `source_object` ("/" for the whole file, with its attributes) of the HDF5
  /// file `source` to `path` in this file (H5Ocopy; groups above it are created).
  void copy_from(const std::filesystem::path& source, const std::string& source_object, const std::string& path);
  /// Writes the file (write_file_atomically: WriteError when the system refuses).
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reading back (tests, `conisim run FILE.h5`, and later replays).
class H5Reader {
 public:
  explicit H5Reader(const std::filesystem::path& path);  // throws std::runtime_error with the path
  ~H5Reader();
  bool exists(const std::string& path) const;
  /// Dataset as row-major doubles; rows and cols out (cols = 1 for 1-D).
  std::vector<double> matrix(const std::string& path, std::size_t* rows, std::size_t* cols) const;
  std::string text(const std::string& path) const;
  /// A 1-D dataset of variable-length strings (H5Writer::strings).
  std::vector<std::string> strings(const std::string& path) const;
  std::string string_attribute(const std::string& object, const std::string& key) const;
  /// The string attribute, or `fallback` when the object has none of that name (older files).
  std::string string_attribute_or(const std::string& object, const std::string& key, const std::string& fallback) const;
  double number_attribute(const std::string& object, const std::string& key) const;
  /// Names of the members of a group, sorted ("" when the group does not exist).
  std::vector<std::string> children(const std::string& group) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace conisim::io
