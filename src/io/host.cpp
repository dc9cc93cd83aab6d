#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <string>

#include "conisim/core/simd.hpp"
#include "conisim/io/build_info.hpp"

namespace conisim {

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string build_target_description() {
  return std::string(build_info().arch) + ", kernels " + std::string(to_string(simd_level()));
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown";
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  }
  const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
  return model + " (" + std::to_string(cpus) + " logical CPUs)";
}

std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace conisim
