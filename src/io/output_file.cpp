#include "conisim/io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "conisim/core/fields.hpp"
#include "conisim/core/input_file.hpp"

namespace conisim::io {
namespace fs = std::filesystem;

namespace {

std::string reason(int err) { return std::strerror(err); }

fs::path directory_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }

/// The directory exists, is a directory and this process may create files in it.
void check_writable_directory(const fs::path& dir, const std::string& what) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    const int e = errno;
    if (e == ENOENT) throw InputError(what + ": directory " + dir.string() + " does not exist");
    throw InputError(what + ": directory " + dir.string() + ": " + reason(e));
  }
  if (!S_ISDIR(st.st_mode))
    throw InputError(what + ": " + dir.string() + " is " + file_type_name(st.st_mode) + ", not a directory");
  // access() also answers EROFS for a read-only file system, for root too.
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(what + ": directory " + dir.string() + " is not writable (" + reason(errno) + ")");
}

/// Removes the temporary file on every path out of write_file_atomically but the successful one.
struct TempFile {
  std::string path;
  int fd = -1;
  bool renamed = false;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!path.empty() && !renamed) ::unlink(path.c_str());
  }
};

[[noreturn]] void fail(const fs::path& target, const std::string& step, int err) {
  throw WriteError("cannot write " + target.string() + ": " + step + ": " + reason(err));
}

}  // namespace

void check_output_file(const fs::path& out, const std::vector<fs::path>& inputs, const std::string& what) {
  if (out.empty()) throw InputError(what + ": empty path");
  struct stat st {};
  if (::lstat(out.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      throw InputError(what + " " + out.string() + " is " + file_type_name(st.st_mode) +
                       "; an output must be a regular file or a new name");
    for (const auto& in : inputs) {
      struct stat is {};
      if (!in.empty() && ::stat(in.c_str(), &is) == 0 && is.st_dev == st.st_dev && is.st_ino == st.st_ino)
        throw InputError(what + " " + out.string() + " is the input " + in.string() +
                         "; writing it would replace the input");
    }
  } else if (errno != ENOENT) {
    throw InputError(what + " " + out.string() + ": " + reason(errno));
  }
  check_writable_directory(directory_of(out), what);
}

void check_output_directory(const fs::path& dir, const std::string& what) {
  if (dir.empty()) throw InputError(what + ": empty path");
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0)
    check_writable_directory(dir, what);
  else if (errno == ENOENT)
    check_writable_directory(directory_of(dir), what);
  else
    throw InputError(what + " " + dir.string() + ": " + reason(errno));
}

void check_file_name(const std::string& name, const std::string& what) {
  const bool bad = name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
                   name.find('\0') != std::string::npos;
  if (bad)
    throw InputError(what + " '" + name +
                     "' cannot name a file (it must be one path component: no '/', not '.' or '..')");
}

void write_file_atomically(const fs::path& target, std::string_view bytes) {
  TempFile tmp;
  for (int n = 0; tmp.fd < 0; ++n) {
    tmp.path = target.string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(n);
    tmp.fd = ::open(tmp.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (tmp.fd < 0 && (errno != EEXIST || n >= 1000)) {
      const int e = errno;
      tmp.path.clear();  // nothing was created
      fail(target, "create a temporary file", e);
    }
  }
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t w = ::write(tmp.fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail(target, "write", errno);
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  if (::fsync(tmp.fd) != 0 && errno != EINVAL) fail(target, "fsync", errno);  // EINVAL: no sync on this file system
  const int fd = tmp.fd;
  tmp.fd = -1;
  if (::close(fd) != 0) fail(target, "close", errno);
  // The target may have been replaced since check_output_file: never rename over a non-regular file.
  struct stat st {};
  if (::lstat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw WriteError("cannot write " + target.string() + ": it is now " + file_type_name(st.st_mode));
  if (::rename(tmp.path.c_str(), target.c_str()) != 0) fail(target, "rename", errno);
  tmp.renamed = true;
  // The rename itself durable: best effort (the target is complete either way).
  const int dir = ::open(directory_of(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void write_file_atomically(const fs::path& target, const std::function<void(std::ostream&)>& write) {
  std::ostringstream out;
  write(out);
  if (!out) throw WriteError("cannot write " + target.string() + ": the output stream failed");
  write_file_atomically(target, out.view());
}

}  // namespace conisim::io
