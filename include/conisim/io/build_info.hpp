#pragma once
#include <string>

namespace conisim {

/// Facts about this build, fixed when the binary was built.
struct BuildInfo {
  const char* version;     // project version (CMake)
  const char* git_commit;  // full hash of HEAD when built, "unknown" outside a git checkout
  bool git_dirty;          // uncommitted changes in the tree when built
  const char* build_type;
  const char* compiler;
  /// The -march level the code was compiled for: "native" (CONISIM_NATIVE) or CONISIM_ARCH's
  /// value ("x86-64-v2" by default). Results are bit-identical only between builds of one level
  /// (docs/building.md), so every output file records it, with the kernels' run-time SIMD level.
  const char* arch;
};
const BuildInfo& build_info();
/// "ARCH, kernels SIMD" as output files record it ("x86-64-v2, kernels avx512"): the build's
/// -march level and simd_level() (conisim/core/simd.hpp), which changes no result.
std::string build_target_description();

/// This machine's host name; UTC time now as ISO 8601 ("2026-12-14T17:09:42Z").
std::string host_name();
/// The CPU's model name and the logical CPUs online ("AMD EPYC 9R14 (2 logical CPUs)"); Linux'
/// /proc/cpuinfo, "unknown" elsewhere.
std::string cpu_model();
std::string utc_now_iso8601();

}  // namespace conisim
