#pragma once
// Seeded random streams. Never global: every consumer owns a Rng derived from
// (campaign or run seed, stream name), so one stream's draws never shift another's and any trial
// replays alone. The generator (xoshiro256**) and the normal sampler are written here, not taken
// from <random>, because std::normal_distribution's output differs between standard libraries
// and we promise the same bits for the same seed.
#include <Eigen/Core>
#include <cstdint>
#include <string_view>

namespace conisim {

/// SplitMix64 step, used to expand seeds (Steele, Lea, Flood 2014).
std::uint64_t splitmix64(std::uint64_t& state);

/// Seed of the named stream `key` under `seed`: splitmix64 of seed xor FNV-1a(key).
std::uint64_t derive_seed(std::uint64_t seed, std::string_view key);

/// Ziggurat tables for the standard normal, 128 layers (Marsaglia and Tsang, J. Stat. Softw.
/// 2000): constants computed once at start-up, identical in every run.
struct ZigguratTables {
  std::uint32_t kn[128];
  double wn[128], fn[128];
  ZigguratTables();
};
extern const ZigguratTables kZiggurat;

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);
  Rng(std::uint64_t seed, std::string_view stream) : Rng(derive_seed(seed, stream)) {}

  std::uint64_t next_u64() {  // xoshiro256** (Blackman, Vigna 2018); inline: it runs per LiDAR return
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal by the ziggurat method (Marsaglia and Tsang 2000, 128 layers, 32-bit draws):
  /// about 4x cheaper than Box-Muller, which matters at 200,000 noisy LiDAR returns per second.
  double normal() {
    const std::uint64_t bits = next_u64();
    const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(bits));
    const int iz = static_cast<int>((bits >> 32) & 127);
    const std::uint32_t mag =
        hz < 0 ? static_cast<std::uint32_t>(-static_cast<std::int64_t>(hz)) : static_cast<std::uint32_t>(hz);
    if (mag < kZiggurat.kn[iz]) return hz * kZiggurat.wn[iz];  // inside the layer's rectangle: ~98 % of draws
    return normal_slow(hz, iz);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  Eigen::Vector3d normal3(double sigma) { return {sigma * normal(), sigma * normal(), sigma * normal()}; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  double normal_slow(std::int32_t hz, int iz);
  std::uint64_t s_[4];
};

}  // namespace conisim
