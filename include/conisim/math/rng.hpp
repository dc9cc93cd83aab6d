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

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);
  Rng(std::uint64_t seed, std::string_view stream) : Rng(derive_seed(seed, stream)) {}

  std::uint64_t next_u64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal by the ziggurat method (Marsaglia and Tsang 2000, 128 layers, 32-bit draws):
  /// about 4x cheaper than Box-Muller, which matters at 200,000 noisy LiDAR returns per second.
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  Eigen::Vector3d normal3(double sigma) { return {sigma * normal(), sigma * normal(), sigma * normal()}; }

 private:
  std::uint64_t s_[4];
};

}  // namespace conisim
