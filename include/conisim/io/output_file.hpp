#pragma once
// Every file conisim writes goes through here (docs/robustness.md, "Outputs"):
//  - check_output_file / check_output_directory, before any work: the target is refused (InputError,
//    exit 2) when it is a directory, a device, a FIFO, a socket or a symbolic link, when it is one of
//    the command's inputs, or when its directory is missing or not writable;
//  - write_file_atomically: the bytes go to a temporary file beside the target, which is written,
//    fsync'ed and closed, and only then renamed over the target. Any failure (full disk, quota, I/O
//    error) removes the temporary file, leaves an existing target untouched and throws WriteError
//    naming the path and the system's reason (exit 1). A reader never sees half a file, and a crash
//    never leaves a file under the target's name that looks valid but is not.
#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace conisim::io {

/// An output could not be written (the system refused a create, write, sync, close or rename):
/// "cannot write <path>: <reason>". The CLI reports it with exit status 1: the input was fine.
struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// `out` may be written by a command whose inputs are `inputs` (InputError otherwise): it does not
/// exist or is a regular file (not a symbolic link, directory, device, FIFO or socket), it is not
/// one of `inputs` (compared by device and inode, so another spelling of the same path is caught),
/// and its directory exists and is writable. `what` names the option in messages ("--out").
void check_output_file(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs,
                       const std::string& what = "--out");

/// The same for an output directory (a campaign's): it is a writable directory, or it does not
/// exist and its parent is one. The files written inside are checked with check_output_file.
void check_output_directory(const std::filesystem::path& dir, const std::string& what = "--out");

/// A name taken from a scenario or campaign file used as a file name inside an output directory:
/// InputError unless it is one path component (no '/', not "." or "..", no NUL, not empty).
void check_file_name(const std::string& name, const std::string& what);

/// Writes `bytes` to `target` whole or not at all (see above). The temporary file is
/// "<target>.tmp-<pid>-<n>" in the target's directory; the target keeps no earlier content.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

/// `write` fills an in-memory stream, which is then written as above. A stream error inside
/// `write` is a WriteError too.
void write_file_atomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write);

}  // namespace conisim::io
