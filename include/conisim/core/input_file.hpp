#pragma once
// Every file conisim reads on a user's behalf is opened through here (docs/robustness.md,
// "Inputs are bounded"): it must be a regular file (after symbolic links) no larger than its
// kind's limit, so `/dev/zero`, a FIFO or a directory given as a scenario, include, base, campaign,
// floors file, point cloud, scan pattern or OctoMap is a fast, located error, never a read that
// exhausts memory or blocks. The messages tell "no such file", "cannot be read (<reason>)", "is a
// directory, not a regular file" and "is N bytes, more than the M a <kind> may have" apart.
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <string>

namespace conisim {

/// Size limits per kind of input (bytes). A scenario or parameter set is a few KiB, a campaign
/// file a few hundred lines; the data files are bounded by what the readers hold in memory.
inline constexpr std::uintmax_t kMaxYamlFileBytes = 16u << 20;          // scenario, include, base, campaign, floors
inline constexpr std::uintmax_t kMaxPointCloudFileBytes = 1u << 30;     // PCD, x,y,z CSV (10^7 ASCII points ~ 0.4 GiB)
inline constexpr std::uintmax_t kMaxScanPatternFileBytes = 256u << 20;  // Livox CSV (10^6 rays ~ 40 MiB)
inline constexpr std::uintmax_t kMaxOctomapFileBytes = 1u << 30;        // .bt / .ot

/// Why an input cannot be read.
enum class InputFileProblem { none, not_found, unreadable, not_regular, too_large };

struct InputFileCheck {
  InputFileProblem problem = InputFileProblem::none;
  std::string reason;  // "no such file", "is a directory, not a regular file", ... ("" when none)
  std::uintmax_t bytes = 0;
};

/// What `path` is as an input of at most `max_bytes` (`kind` names it in the reason: "scenario file").
InputFileCheck check_input_file(const std::filesystem::path& path, const char* kind, std::uintmax_t max_bytes);

/// The whole file into *text, read only after the checks passed on the opened descriptor (no race
/// with a file replaced in between); the returned check says why not otherwise (*text is then empty).
InputFileCheck try_read_input_file(const std::filesystem::path& path, const char* kind, std::uintmax_t max_bytes,
                                   std::string* text);
/// try_read_input_file, throwing InputError "<path>: <reason>" when it fails.
std::string read_input_file(const std::filesystem::path& path, const char* kind, std::uintmax_t max_bytes);

/// InputError "<path>: <reason>" unless check_input_file passes: for readers that open the file
/// themselves (OctoMap, the CSV and PCD readers).
void require_input_file(const std::filesystem::path& path, const char* kind, std::uintmax_t max_bytes);

/// "a directory", "a FIFO", "a character device", ... for a stat mode.
const char* file_type_name(mode_t mode);

/// `text` as it may be quoted in a message: control characters and bytes >= 0x7f escaped
/// ("\r", "\t", "\x00"), at most `max_chars` characters of it (then "...").
std::string printable(const std::string& text, std::size_t max_chars = 60);

}  // namespace conisim
