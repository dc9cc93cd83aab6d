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
};
const BuildInfo& build_info();

/// This machine's host name; UTC time now as ISO 8601 ("2026-12-14T17:09:42Z").
std::string host_name();
/// The CPU's model name and the logical CPUs online ("AMD EPYC 9R14 (2 logical CPUs)"); Linux'
/// /proc/cpuinfo, "unknown" elsewhere.
std::string cpu_model();
std::string utc_now_iso8601();

}  // namespace conisim
