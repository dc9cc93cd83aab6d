// Fuzzes what conisim itself reads from a campaign.h5 -- read_campaign_file, the record of every
// row and build_campaign_table -- on well-formed HDF5 files with hostile contents: the input
// bytes choose which datasets exist, their shapes, types and values (NaN, Inf, negative, huge,
// fractional), the axes and their levels, the outcome labels and the header attributes.
// The byte-level HDF5 format is libhdf5's to parse; campaign_h5_bytes_fuzz.cpp feeds it raw
// bytes, but is not run for time in CI: libhdf5 1.10 has memory errors of its own on forged
// files (tests/fuzz/README.md).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "conisim/core/fields.hpp"
#include "conisim/io/h5.hpp"
#include "conisim/campaign/campaign.hpp"
#include "conisim/sim/simulation.hpp"
#include "campaign_file_reads.hpp"
#include "fuzz_input.hpp"

namespace {

/// Draws from the input bytes; zeros once they run out.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  int below(int n) { return n <= 1 ? 0 : byte() % n; }
  bool flip(int one_in) { return below(one_in) == 0; }
  double number() {
    static const double special[] = {0.0,
                                     1.0,
                                     2.0,
                                     3.0,
                                     -1.0,
                                     0.5,
                                     1e9,
                                     -0.0,
                                     std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::infinity(),
                                     4800.0,
                                     1e300};
    const int k = below(16);
    if (k < 12) return special[k];
    if (k < 15) return static_cast<double>(byte());
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = bits << 8 | byte();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  std::string text() {
    static const char* words[] = {"planner",
                                  "speed",
                                  "task",
                                  "obstacles",
                                  "coni_oa",
                                  "vo",
                                  "slow",
                                  "fast",
                                  "success",
                                  "collision",
                                  "",
                                  "1",
                                  "18446744073709551615",
                                  "99999999999999999999",
                                  "-3",
                                  "leader_following"};
    return words[below(16)];
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, pos_ = 0;
};

void write_file(Bytes& b, const std::filesystem::path& path) {
  conisim::io::H5Writer w(path);
  auto strings = [&](const std::string& name, std::vector<std::string> v) {
    if (b.flip(8)) {  // the wrong type: numbers where text is expected
      std::vector<double> x(v.size(), 1.0);
      w.matrix(name, x.data(), x.size(), 1, {});
    } else {
      w.strings(name, v);
    }
  };
  if (!b.flip(16)) w.text("/header/fingerprint", b.text());
  if (!b.flip(16)) w.text("/header/campaign_file", b.text());
  if (!b.flip(16)) w.attribute("/", "trials_per_cell", b.number());
  if (!b.flip(16)) w.attribute("/", "complete", static_cast<std::int64_t>(b.below(3)));
  std::vector<std::string> axes;
  for (int a = 0, n = b.below(4); a < n; ++a) axes.push_back(b.text());
  if (!b.flip(16)) strings("/header/axis_order", axes);
  std::set<std::string> distinct(axes.begin(), axes.end());  // an axis named twice has one level table
  for (const auto& a : distinct) {
    std::vector<std::string> levels;
    for (int l = 0, n = b.below(4); l < n; ++l) levels.push_back(b.text());
    if (!b.flip(16) && !a.empty()) strings("/header/axes/" + a, levels);
  }
  std::vector<std::string> labels;
  for (const auto& e : conisim::enum_labels(conisim::TrialOutcome{})) labels.push_back(e.label);
  labels.resize(static_cast<std::size_t>(b.below(static_cast<int>(labels.size()) + 1)));
  if (!b.flip(16)) strings("/enums/trial_outcome", labels);
  const std::size_t rows = static_cast<std::size_t>(b.below(6));
  std::vector<std::string> columns = conisim::campaign_numeric_columns();
  for (const auto& a : distinct) columns.push_back("level_" + a);
  for (const auto& c : columns) {
    if (b.flip(24) || c == "level_") continue;  // missing
    const std::size_t n = b.flip(16) ? rows + 1 : rows, cols = b.flip(24) ? 2 : 1;
    std::vector<double> v(n * cols);
    for (auto& x : v) x = b.flip(2) ? static_cast<double>(b.below(4)) : b.number();
    w.matrix("/trials/" + c, v.data(), n, cols, {});
  }
  for (const char* c : {"key", "seed", "message"}) {
    if (b.flip(24)) continue;
    std::vector<std::string> v(b.flip(16) ? rows + 1 : rows);
    for (auto& s : v) s = b.text();
    strings(std::string("/trials/") + c, v);
  }
  w.commit();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  const auto file = conisim::fuzz::scratch_dir() / "campaign.h5";
  write_file(b, file);
  conisim::fuzz::read_campaign_file_every_way(file);
  return 0;
}
