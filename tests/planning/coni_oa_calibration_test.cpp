#include "conisim/planning/coni_oa_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace conisim {
namespace {

/// A ring of points on the pillar's surface facing the UAV, as a noise-free sensor would return it.
std::vector<Eigen::Vector3f> pillar_face(const Eigen::Vector3d& p_NB_N, double radius_m) {
  std::vector<Eigen::Vector3f> pts;
  const double towards = std::atan2(p_NB_N.y(), p_NB_N.x());
  for (int i = -20; i <= 20; ++i)
    for (double z : {0.5, 1.0, 1.5, 2.0}) {
      const double a = towards + 0.05 * i;
      pts.emplace_back(static_cast<float>(radius_m * std::cos(a)), static_cast<float>(radius_m * std::sin(a)),
                       static_cast<float>(z));
    }
  return pts;
}

TEST(ConiOaCalibration, ProfilesEveryDistanceAndSuggestsWeightsThatHitTheOnsetAndReversal) {
  const ConiOaParams p;
  const ConiOaCalibrationOptions o;
  int calls = 0;
  const ConiOaCalibration c = calibrate_coni_oa(p, o, [&](const Eigen::Vector3d& p_NB_N) {
    ++calls;
    EXPECT_DOUBLE_EQ(p_NB_N.z(), o.uav_height_m);
    EXPECT_LT(p_NB_N.x(), -o.pillar_radius_m);  // in front of the pillar's surface
    return pillar_face(p_NB_N, o.pillar_radius_m);
  });
  ASSERT_EQ(c.rows.size(), 100u);  // 0.05 .. 5.0 m in 0.05 m steps
  EXPECT_EQ(calls, 100);
  EXPECT_NEAR(c.rows.front().distance_m, 0.05, 1e-12);
  EXPECT_NEAR(c.rows.back().distance_m, 5.0, 1e-9);
  EXPECT_NEAR(c.nearest(1.0).distance_m, 1.0, 1e-9);
  EXPECT_EQ(c.nearest(1.0).points, 164.0);
  // The weight sum falls with distance; the suggestion puts D_scal^2 S = 1 at the onset and
  // D_scal^2 S / w_max = 1 at the reversal.
  EXPECT_GT(c.nearest(0.5).S, c.nearest(1.5).S);
  EXPECT_NEAR(c.suggested_d_scal_m * c.suggested_d_scal_m * c.nearest(o.onset_m).S, 1.0, 1e-12);
  EXPECT_NEAR(c.suggested_d_scal_m * c.suggested_d_scal_m * c.nearest(o.reverse_m).S / c.suggested_w_max, 1.0, 1e-12);
  for (const ConiOaCalibrationRow& r : c.rows) EXPECT_GE(r.r_norm, 0.0);
}

TEST(ConiOaCalibration, RejectsAnOnsetThatDoesNotExceedTheReversal) {
  auto none = [](const Eigen::Vector3d&) { return std::vector<Eigen::Vector3f>{}; };
  ConiOaCalibrationOptions o;
  o.onset_m = 0.5;
  o.reverse_m = 0.5;
  EXPECT_THROW(calibrate_coni_oa(ConiOaParams{}, o, none), std::invalid_argument);
  o.onset_m = 1.0;
  o.reverse_m = 0.0;
  EXPECT_THROW(calibrate_coni_oa(ConiOaParams{}, o, none), std::invalid_argument);
}

}  // namespace
}  // namespace conisim
