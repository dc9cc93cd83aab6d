#include "conisim/math/rng.hpp"

#include <cmath>

namespace conisim {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t derive_seed(std::uint64_t seed, std::string_view key) {
  std::uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a, 64 bit
  for (unsigned char c : key) {
    h ^= c;
    h *= 0x100000001B3ull;
  }
  std::uint64_t state = seed ^ h;
  return splitmix64(state);
}

Rng::Rng(std::uint64_t seed) {
  std::uint64_t state = seed;
  for (auto& s : s_) s = splitmix64(state);
}

ZigguratTables::ZigguratTables() {
  const double m1 = 2147483648.0, vn = 9.91256303526217e-3;
  double dn = 3.442619855899, tn = dn;
  const double q = vn / std::exp(-0.5 * dn * dn);
  kn[0] = static_cast<std::uint32_t>((dn / q) * m1);
  kn[1] = 0;
  wn[0] = q / m1;
  wn[127] = dn / m1;
  fn[0] = 1.0;
  fn[127] = std::exp(-0.5 * dn * dn);
  for (int i = 126; i >= 1; --i) {
    dn = std::sqrt(-2.0 * std::log(vn / dn + std::exp(-0.5 * dn * dn)));
    kn[i + 1] = static_cast<std::uint32_t>((dn / tn) * m1);
    tn = dn;
    fn[i] = std::exp(-0.5 * dn * dn);
    wn[i] = dn / m1;
  }
}

const ZigguratTables kZiggurat;

double Rng::normal_slow(std::int32_t hz, int iz) {
  constexpr double r = 3.442619855899;  // start of the tail
  for (;;) {
    const double x = hz * kZiggurat.wn[iz];
    if (iz == 0) {  // the tail beyond r
      double xt, y;
      do {
        xt = -std::log(1.0 - uniform()) / r;
        y = -std::log(1.0 - uniform());
      } while (y + y < xt * xt);
      return hz > 0 ? r + xt : -r - xt;
    }
    if (kZiggurat.fn[iz] + uniform() * (kZiggurat.fn[iz - 1] - kZiggurat.fn[iz]) < std::exp(-0.5 * x * x)) return x;
    const std::uint64_t bits = next_u64();
    hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(bits));
    iz = static_cast<int>((bits >> 32) & 127);
    const std::uint32_t mag =
        hz < 0 ? static_cast<std::uint32_t>(-static_cast<std::int64_t>(hz)) : static_cast<std::uint32_t>(hz);
    if (mag < kZiggurat.kn[iz]) return hz * kZiggurat.wn[iz];
  }
}

}  // namespace conisim
