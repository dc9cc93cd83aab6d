// Fuzzes the point-cloud readers: the same bytes as a PCD file (ASCII or binary DATA) and as an
// x,y,z CSV. Every point read back must be finite (the readers' contract).
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "conisim/core/fields.hpp"
#include "conisim/io/pointcloud.hpp"
#include "fuzz_input.hpp"

namespace {
void check(const std::vector<Eigen::Vector3f>& points) {
  for (const auto& p : points)
    if (!p.allFinite()) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    check(conisim::io::read_pcd(conisim::fuzz::write_input("cloud.pcd", data, size)));
  } catch (const conisim::InputError&) {
  }
  try {
    check(conisim::io::read_xyz_csv(conisim::fuzz::write_input("cloud.csv", data, size)));
  } catch (const conisim::InputError&) {
  }
  return 0;
}
