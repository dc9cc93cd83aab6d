#include "conisim/io/h5.hpp"

#include <H5Cpp.h>

#include <algorithm>
#include <stdexcept>
#include <string_view>

#include "conisim/io/output_file.hpp"

namespace conisim::io {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '/') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

H5::StrType variable_string() {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

void write_string_attr(H5::H5Object& obj, const std::string& key, const std::string& value) {
  const H5::StrType t = variable_string();
  if (obj.attrExists(key)) obj.removeAttr(key);
  H5::Attribute a = obj.createAttribute(key, t, H5::DataSpace(H5S_SCALAR));
  a.write(t, value);
}

}  // namespace

struct H5Writer::Impl {
  fs::path final_path;
  H5::H5File file;
  bool committed = false;

  /// Creates the groups above `path`; returns the normalised absolute path.
  std::string parent_groups(const std::string& path) {
    const auto parts = split_path(path);
    std::string cur;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      cur += "/" + parts[i];
      if (i + 1 < parts.size() && !file.nameExists(cur)) file.createGroup(cur);
    }
    return cur;
  }
  /// Calls f(H5::H5Object&) on the group or dataset at `object`.
  template <class F> void with_object(const std::string& object, F&& f) {
    if (object == "/" || object.empty()) {
      H5::Group g = file.openGroup("/");
      f(g);
    } else if (file.childObjType(object) == H5O_TYPE_GROUP) {
      H5::Group g = file.openGroup(object);
      f(g);
    } else {
      H5::DataSet d = file.openDataSet(object);
      f(d);
    }
  }
};

H5Writer::H5Writer(fs::path final_path) : impl_(std::make_unique<Impl>()) {
  H5::Exception::dontPrint();
  impl_->final_path = std::move(final_path);
  // The file is built in memory (the core driver, no backing store) and reaches the disk only in
  // commit(), through write_file_atomically: HDF5 never meets a full disk or an I/O error, whose
  // paths in libhdf5 1.10 could crash while closing (docs/robustness.md, "Outputs").
  try {
    H5::FileAccPropList access;
    access.setCore(1 << 20, false);
    impl_->file = H5::H5File(impl_->final_path.string(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot create " + impl_->final_path.string() + " in memory: " + e.getDetailMsg());
  }
}

H5Writer::~H5Writer() {
  try {
    if (!impl_->committed) impl_->file.close();
  } catch (...) {
  }
}

void H5Writer::matrix(const std::string& path, const double* data, std::size_t rows, std::size_t cols,
                      const DatasetInfo& info) {
  const std::string full = impl_->parent_groups(path);
  const hsize_t dims2[2] = {rows, cols};
  const hsize_t dims1[1] = {rows};
  H5::DataSpace space = cols == 1 ? H5::DataSpace(1, dims1) : H5::DataSpace(2, dims2);
  H5::DSetCreatPropList props;
  if (rows > 0) {  // chunked + deflate keeps long time series small
    const hsize_t chunk_rows = std::min<hsize_t>(rows, 4096);
    const hsize_t chunk2[2] = {chunk_rows, cols};
    const hsize_t chunk1[1] = {chunk_rows};
    props.setChunk(cols == 1 ? 1 : 2, cols == 1 ? chunk1 : chunk2);
    props.setDeflate(4);
  }
  H5::DataSet ds = impl_->file.createDataSet(full, H5::PredType::NATIVE_DOUBLE, space, props);
  if (rows > 0) ds.write(data, H5::PredType::NATIVE_DOUBLE);
  write_string_attr(ds, "units", info.units);
  write_string_attr(ds, "frame", info.frame);
  write_string_attr(ds, "description", info.description);
  write_string_attr(ds, "columns", info.columns);
}

void H5Writer::text(const std::string& path, const std::string& value, const std::string& description) {
  const std::string full = impl_->parent_groups(path);
  const H5::StrType t = variable_string();
  H5::DataSet ds = impl_->file.createDataSet(full, t, H5::DataSpace(H5S_SCALAR));
  ds.write(value, t);
  if (!description.empty()) write_string_attr(ds, "description", description);
}

void H5Writer::strings(const std::string& path, const std::vector<std::string>& values,
                       const std::string& description) {
  const std::string full = impl_->parent_groups(path);
  const H5::StrType t = variable_string();
  const hsize_t dims[1] = {values.size()};
  H5::DataSet ds = impl_->file.createDataSet(full, t, H5::DataSpace(1, dims));
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (!values.empty()) ds.write(ptrs.data(), t);
  if (!description.empty()) write_string_attr(ds, "description", description);
}

namespace {
template <class T>
void write_scalar_attr(H5::H5Object& obj, const std::string& key, const H5::PredType& type, T value) {
  if (obj.attrExists(key)) obj.removeAttr(key);
  obj.createAttribute(key, type, H5::DataSpace(H5S_SCALAR)).write(type, &value);
}
}  // namespace

void H5Writer::attribute(const std::string& object, const std::string& key, const std::string& value) {
  impl_->with_object(object, [&](H5::H5Object& o) { write_string_attr(o, key, value); });
}

void H5Writer::attribute(const std::string& object, const std::string& key, double value) {
  impl_->with_object(object, [&](H5::H5Object& o) { write_scalar_attr(o, key, H5::PredType::NATIVE_DOUBLE, value); });
}

void H5Writer::attribute(const std::string& object, const std::string& key, std::int64_t value) {
  impl_->with_object(object, [&](H5::H5Object& o) { write_scalar_attr(o, key, H5::PredType::NATIVE_INT64, value); });
}

void H5Writer::copy_from(const fs::path& source, const std::string& source_object, const std::string& path) {
  const std::string full = impl_->parent_groups(path);
  const hid_t src = H5Fopen(source.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (src < 0) throw std::runtime_error(source.string() + ": not a readable HDF5 file");
  const std::string from = source_object == "/" || source_object.empty() ? "." : source_object;
  const herr_t status = H5Ocopy(src, from.c_str(), impl_->file.getId(), full.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(src);
  if (status < 0) throw std::runtime_error("cannot copy " + source.string() + ":" + source_object + " to " + full);
}

void H5Writer::commit() {
  std::vector<char> image;
  try {
    impl_->file.flush(H5F_SCOPE_GLOBAL);
    const ssize_t bytes = H5Fget_file_image(impl_->file.getId(), nullptr, 0);
    if (bytes < 0) throw std::runtime_error("cannot take the file image of " + impl_->final_path.string());
    image.resize(static_cast<std::size_t>(bytes));
    if (H5Fget_file_image(impl_->file.getId(), image.data(), image.size()) != bytes)
      throw std::runtime_error("cannot take the file image of " + impl_->final_path.string());
    impl_->file.close();
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot finish " + impl_->final_path.string() + ": " + e.getDetailMsg());
  }
  impl_->committed = true;  // closed: the destructor has nothing left to do
  write_file_atomically(impl_->final_path, std::string_view(image.data(), image.size()));
}

// -----------------------------------------------------------------------------------------------
struct H5Reader::Impl {
  H5::H5File file;
  std::string name;
  std::uintmax_t file_bytes = 0;

  /// The extent of a dataset of rank <= max_rank, refusing more elements than the file could
  /// hold: a hostile header claiming 2^40 rows is an error, not a huge allocation. Deflate
  /// compresses at most about 1032:1, so a real dataset's bytes fit in 1100 x the file's.
  std::vector<hsize_t> extent(const H5::DataSet& ds, const std::string& path, int max_rank,
                              std::size_t element_bytes) const {
    const H5::DataSpace space = ds.getSpace();
    const int rank = space.getSimpleExtentNdims();
    if (rank < 0 || rank > max_rank)
      throw std::runtime_error(name + ": dataset " + path + " has rank " + std::to_string(rank) +
                               ", expected at most " + std::to_string(max_rank));
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 1)), 1);
    if (rank > 0) space.getSimpleExtentDims(dims.data());
    long double elements = 1;
    for (hsize_t d : dims) elements *= static_cast<long double>(d);
    if (elements * static_cast<long double>(element_bytes) >
        1100.0L * static_cast<long double>(file_bytes) + 1048576.0L)
      throw std::runtime_error(name + ": dataset " + path + " claims " + std::to_string(static_cast<double>(elements)) +
                               " elements, more than the file's " + std::to_string(file_bytes) + " bytes hold");
    return dims;
  }

  H5::Attribute open_attribute(const std::string& object, const std::string& key) {
    if (object == "/" || object.empty()) return file.openGroup("/").openAttribute(key);
    if (file.childObjType(object) == H5O_TYPE_GROUP) return file.openGroup(object).openAttribute(key);
    return file.openDataSet(object).openAttribute(key);
  }
};

H5Reader::H5Reader(const fs::path& path) : impl_(std::make_unique<Impl>()) {
  H5::Exception::dontPrint();
  impl_->name = path.string();
  std::error_code ec;
  impl_->file_bytes = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot read (" + ec.message() + ")");
  try {
    impl_->file = H5::H5File(path.string(), H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(path.string() + ": not a readable HDF5 file (" + e.getDetailMsg() + ")");
  }
}

H5Reader::~H5Reader() = default;

bool H5Reader::exists(const std::string& path) const {
  std::string cur;
  try {
    for (const auto& part : split_path(path)) {
      cur += "/" + part;
      if (!impl_->file.nameExists(cur)) return false;
    }
  } catch (const H5::Exception& e) {  // a damaged link table: H5::Exception is no std::exception
    throw std::runtime_error(impl_->name + ": cannot look up " + cur + " (" + e.getDetailMsg() + ")");
  }
  return true;
}

std::vector<double> H5Reader::matrix(const std::string& path, std::size_t* rows, std::size_t* cols) const {
  try {
    H5::DataSet ds = impl_->file.openDataSet(path);
    if (ds.getTypeClass() != H5T_FLOAT && ds.getTypeClass() != H5T_INTEGER)
      throw std::runtime_error(impl_->name + ": dataset " + path + " is not numeric");
    const std::vector<hsize_t> dims = impl_->extent(ds, path, 2, ds.getDataType().getSize());
    *rows = dims[0];
    *cols = dims.size() == 2 ? dims[1] : 1;
    std::vector<double> out(*rows * *cols);
    if (!out.empty()) ds.read(out.data(), H5::PredType::NATIVE_DOUBLE);
    return out;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(impl_->name + ": cannot read dataset " + path + " (" + e.getDetailMsg() + ")");
  }
}

std::string H5Reader::text(const std::string& path) const {
  try {
    H5::DataSet ds = impl_->file.openDataSet(path);
    if (ds.getTypeClass() != H5T_STRING) throw std::runtime_error(impl_->name + ": dataset " + path + " is not text");
    if (impl_->extent(ds, path, 0, 1).front() != 1)
      throw std::runtime_error(impl_->name + ": dataset " + path + " is not one text");
    std::string s;
    ds.read(s, ds.getStrType());
    return s;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(impl_->name + ": cannot read text " + path + " (" + e.getDetailMsg() + ")");
  }
}

std::vector<std::string> H5Reader::strings(const std::string& path) const {
  try {
    H5::DataSet ds = impl_->file.openDataSet(path);
    if (ds.getTypeClass() != H5T_STRING || !ds.getStrType().isVariableStr())
      throw std::runtime_error(impl_->name + ": dataset " + path + " is not a list of variable-length strings");
    const hsize_t n = impl_->extent(ds, path, 1, 1).front();  // each element takes at least a byte
    std::vector<char*> ptrs(n, nullptr);
    const H5::StrType t = ds.getStrType();
    if (n > 0) ds.read(ptrs.data(), t);
    std::vector<std::string> out;
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    if (n > 0) H5Dvlen_reclaim(t.getId(), ds.getSpace().getId(), H5P_DEFAULT, ptrs.data());
    return out;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(impl_->name + ": cannot read strings " + path + " (" + e.getDetailMsg() + ")");
  }
}

std::string H5Reader::string_attribute(const std::string& object, const std::string& key) const {
  try {
    H5::Attribute a = impl_->open_attribute(object, key);
    std::string s;
    a.read(a.getStrType(), s);
    return s;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(impl_->name + ": no string attribute " + key + " on " + object);
  }
}

std::string H5Reader::string_attribute_or(const std::string& object, const std::string& key,
                                          const std::string& fallback) const {
  try {
    H5::Attribute a = impl_->open_attribute(object, key);
    std::string s;
    a.read(a.getStrType(), s);
    return s;
  } catch (const H5::Exception&) {
    return fallback;
  }
}

double H5Reader::number_attribute(const std::string& object, const std::string& key) const {
  try {
    H5::Attribute a = impl_->open_attribute(object, key);
    double x = 0.0;
    a.read(H5::PredType::NATIVE_DOUBLE, &x);
    return x;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(impl_->name + ": no numeric attribute " + key + " on " + object);
  }
}

std::vector<std::string> H5Reader::children(const std::string& group) const {
  std::vector<std::string> out;
  if (!exists(group)) return out;
  try {
    H5::Group g = impl_->file.openGroup(group);
    for (hsize_t i = 0; i < g.getNumObjs(); ++i) out.push_back(g.getObjnameByIdx(i));
  } catch (const H5::Exception& e) {
    throw std::runtime_error(impl_->name + ": " + group + " is not a group (" + e.getDetailMsg() + ")");
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace conisim::io
