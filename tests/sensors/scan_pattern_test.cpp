#include "conisim/sensors/scan_pattern.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace conisim {
namespace {
namespace fs = std::filesystem;

const std::string kLivoxHead = CONISIM_SOURCE_DIR "/tests/data/livox_mid360_pattern_head4000.csv";

/// Fraction of the FOV's 1 x 1 deg cells (360 x 59) hit by rays [0, n).
double coverage(const ScanPattern& p, std::int64_t n) {
  std::set<int> cells;
  for (std::int64_t i = 0; i < n; ++i) {
    const int a = static_cast<int>(std::floor(p.azimuth_deg(i))) % 360;
    const int e = static_cast<int>(std::floor(p.elevation_deg(i) + 7.0));
    if (e >= 0 && e < 59) cells.insert(e * 360 + (a + 360) % 360);
  }
  return static_cast<double>(cells.size()) / (360.0 * 59.0);
}

TEST(ScanPattern, LivoxSyntheticMatchesTheMid360Fov) {
  const ScanPattern p = ScanPattern::build(ScanPatternParams{});
  EXPECT_EQ(p.rate_hz(), 200000.0);
  EXPECT_EQ(p.size(), 800000u);  // 4 s table
  double lo = 90, hi = -90;
  for (std::int64_t i = 0; i < 200000; ++i) {
    lo = std::min(lo, p.elevation_deg(i));
    hi = std::max(hi, p.elevation_deg(i));
    ASSERT_NEAR(p.direction(i).norm(), 1.0, 1e-12);
  }
  EXPECT_NEAR(lo, -7.0, 0.05);
  EXPECT_NEAR(hi, 52.0, 0.05);
}

TEST(ScanPattern, SyntheticCoverageGrowsAndIsNonRepetitive) {
  // Documented in docs/lidar.md: 1x1 deg cells of the FOV covered after one frame and after 1 s.
  const ScanPattern p = ScanPattern::build(ScanPatternParams{});
  const double c01 = coverage(p, 20000), c1 = coverage(p, 200000);
  RecordProperty("coverage_0_1s", std::to_string(c01));
  RecordProperty("coverage_1s", std::to_string(c1));
  EXPECT_GT(c01, 0.15);
  EXPECT_GT(c1, 0.9);
  EXPECT_GT(c1, c01 + 0.3);
  // Frame k and frame k+1 fire in different directions (non-repetitive).
  int same = 0;
  for (int i = 0; i < 20000; ++i) same += (p.direction(i) - p.direction(i + 20000)).norm() < 1e-3;
  EXPECT_LT(same, 200);
}

TEST(ScanPattern, LivoxCsvReplaysTheRealFormat) {
  const ScanPattern p = ScanPattern::from_csv(kLivoxHead, 200000.0);
  ASSERT_EQ(p.size(), 4000u);
  EXPECT_NEAR(p.azimuth_deg(0), 268.99, 1e-9);
  EXPECT_NEAR(p.elevation_deg(0), 90.0 - 37.838, 1e-9);
  EXPECT_NEAR(p.elevation_deg(4000), p.elevation_deg(0), 0.0);  // the table repeats
  double lo = 90, hi = -90;
  for (std::int64_t i = 0; i < 4000; ++i) lo = std::min(lo, p.elevation_deg(i)), hi = std::max(hi, p.elevation_deg(i));
  EXPECT_GE(lo, -7.2);
  EXPECT_LE(hi, 52.2);
}

TEST(ScanPattern, SyntheticAndRealAgreeOnFirstFrameCoverageScale) {
  // Over the same 20 ms (4000 rays) the synthetic and real patterns cover the FOV alike
  // (within a factor of 1.5): same beam count, spin rate and sweep speed.
  const ScanPattern real = ScanPattern::from_csv(kLivoxHead, 200000.0);
  const ScanPattern syn = ScanPattern::build(ScanPatternParams{});
  const double cr = coverage(real, 4000), cs = coverage(syn, 4000);
  RecordProperty("coverage_20ms_real", std::to_string(cr));
  RecordProperty("coverage_20ms_synthetic", std::to_string(cs));
  EXPECT_LT(std::max(cr, cs) / std::min(cr, cs), 1.5);
}

TEST(ScanPattern, SpinningPatternHasChannelsAndResolution) {
  ScanPatternParams q;
  q.type = ScanPatternType::spinning;
  const ScanPattern p = ScanPattern::build(q);
  EXPECT_EQ(p.size(), 16u * 1800u);
  EXPECT_NEAR(p.rate_hz(), 16 * 1800 * 10.0, 1e-9);
  EXPECT_NEAR(p.elevation_deg(0), -15.0, 1e-12);
  EXPECT_NEAR(p.elevation_deg(15), 15.0, 1e-12);
  EXPECT_NEAR(p.azimuth_deg(16), 0.2, 1e-12);
}

TEST(ScanPattern, MalformedCsvNamesFileAndLine) {
  const fs::path f = fs::temp_directory_path() / "conisim_bad_pattern.csv";
  std::ofstream(f) << "Time/s,Azimuth/deg,Zenith/deg\n1,10,80\n2,11,x\n";
  try {
    ScanPattern::from_csv(f, 200000.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(f.string() + ":3:"), std::string::npos) << e.what();
  }
  std::ofstream(f) << "1,10,200\n";
  EXPECT_THROW(ScanPattern::from_csv(f, 200000.0), InputError);  // zenith out of range
  std::ofstream(f) << "";
  EXPECT_THROW(ScanPattern::from_csv(f, 200000.0), InputError);  // no rows
  EXPECT_THROW(ScanPattern::from_csv(fs::temp_directory_path() / "conisim_no_such.csv", 1.0), InputError);
  fs::remove(f);
}

}  // namespace
}  // namespace conisim
