#include "conisim/core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "conisim/core/fields.hpp"

namespace conisim {
namespace {

std::string human_bytes(std::uintmax_t b) {
  char buf[32];
  if (b >= (1u << 30))
    std::snprintf(buf, sizeof buf, "%.1f GiB", static_cast<double>(b) / static_cast<double>(1u << 30));
  else if (b >= (1u << 20))
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(b) / static_cast<double>(1u << 20));
  else
    std::snprintf(buf, sizeof buf, "%ju bytes", b);
  return buf;
}

InputFileCheck check_stat(const struct stat& st, const char* kind, std::uintmax_t max_bytes) {
  InputFileCheck c;
  c.bytes = static_cast<std::uintmax_t>(st.st_size);
  if (!S_ISREG(st.st_mode)) {
    c.problem = InputFileProblem::not_regular;
    c.reason = std::string("is ") + file_type_name(st.st_mode) + ", not a regular file";
  } else if (c.bytes > max_bytes) {
    c.problem = InputFileProblem::too_large;
    c.reason = "is " + human_bytes(c.bytes) + ", more than the " + human_bytes(max_bytes) + " a " + kind + " may have";
  }
  return c;
}

InputFileCheck from_errno(int e) {
  InputFileCheck c;
  c.problem = e == ENOENT || e == ENOTDIR ? InputFileProblem::not_found : InputFileProblem::unreadable;
  c.reason = c.problem == InputFileProblem::not_found ? "no such file"
                                                      : std::string("cannot be read (") + std::strerror(e) + ")";
  return c;
}

}  // namespace

const char* file_type_name(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "of an unknown kind";
}

InputFileCheck check_input_file(const std::filesystem::path& path, const char* kind, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return from_errno(errno);
  return check_stat(st, kind, max_bytes);
}

void require_input_file(const std::filesystem::path& path, const char* kind, std::uintmax_t max_bytes) {
  const InputFileCheck c = check_input_file(path, kind, max_bytes);
  if (c.problem != InputFileProblem::none) throw InputError(path.string() + ": " + c.reason);
  // A file that exists but cannot be opened (permissions): the open's own reason.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw InputError(path.string() + ": " + from_errno(errno).reason);
  ::close(fd);
}

InputFileCheck try_read_input_file(const std::filesystem::path& path, const char* kind, std::uintmax_t max_bytes,
                                   std::string* text) {
  text->clear();
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat on the descriptor then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return from_errno(errno);
  struct stat st {};
  InputFileCheck c = ::fstat(fd, &st) == 0 ? check_stat(st, kind, max_bytes) : from_errno(errno);
  if (c.problem == InputFileProblem::none) {
    text->resize(static_cast<std::size_t>(c.bytes));
    std::size_t got = 0;
    // What fstat reported, and never a byte past the limit if the file grows (or, like /proc,
    // reports 0 and has more).
    for (;;) {
      if (got == text->size()) {
        if (text->size() > max_bytes) break;
        text->resize(static_cast<std::size_t>(std::min<std::uintmax_t>(max_bytes + 1, text->size() + 65536)));
      }
      const ssize_t n = ::read(fd, text->data() + got, text->size() - got);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        c = from_errno(errno);
        break;
      }
      if (n == 0) break;
      got += static_cast<std::size_t>(n);
    }
    text->resize(got);
    if (c.problem == InputFileProblem::none && got > max_bytes) {
      c.problem = InputFileProblem::too_large;
      c.reason = std::string("grew past the ") + human_bytes(max_bytes) + " a " + kind + " may have while being read";
    }
  }
  ::close(fd);
  if (c.problem != InputFileProblem::none) text->clear();
  return c;
}

std::string read_input_file(const std::filesystem::path& path, const char* kind, std::uintmax_t max_bytes) {
  std::string text;
  const InputFileCheck c = try_read_input_file(path, kind, max_bytes, &text);
  if (c.problem != InputFileProblem::none) throw InputError(path.string() + ": " + c.reason);
  return text;
}

std::string printable(const std::string& text, std::size_t max_chars) {
  std::string out;
  std::size_t shown = 0;
  for (const char ch : text) {
    if (shown == max_chars) return out + "...";
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (c == '\n')
      out += "\\n";
    else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;  // UTF-8 passes through
    }
    ++shown;
  }
  return out;
}

}  // namespace conisim
