#include "conisim/math/rotation.hpp"

#include <gtest/gtest.h>

namespace conisim {
namespace {

Vec4<double> random_unit_quat(int i) {
  Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 + 0.7 * i, Eigen::Vector3d(1.0, -0.5 * i, 0.2 + i).normalized()));
  return to_wxyz(q);
}

TEST(Rotation, QuatMulMatchesEigenHamiltonProduct) {
  for (int i = 0; i < 5; ++i) {
    const Vec4<double> a = random_unit_quat(i), b = random_unit_quat(i + 7);
    const Vec4<double> ours = quat_mul<double>(a, b);
    const Vec4<double> eigen = to_wxyz(from_wxyz(a) * from_wxyz(b));
    EXPECT_LT((ours - eigen).norm(), 1e-15);
    EXPECT_LT((quat_left<double>(a) * b - ours).norm(), 1e-15);
    EXPECT_LT((quat_right<double>(b) * a - ours).norm(), 1e-15);
  }
}

TEST(Rotation, MatrixAndZAxisMatchEigen) {
  for (int i = 0; i < 5; ++i) {
    const Vec4<double> q = random_unit_quat(i);
    const Eigen::Matrix3d R = from_wxyz(q).toRotationMatrix();
    EXPECT_LT((quat_to_matrix<double>(q) - R).norm(), 1e-15);
    EXPECT_LT((quat_z_axis<double>(q) - R.col(2)).norm(), 1e-15);
  }
}

TEST(Rotation, SkewIsCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.1, 0.4);
  EXPECT_LT((skew<double>(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(Rotation, RpyAndExpAgreeForSingleAxes) {
  EXPECT_LT(quat_from_rpy(0.0, 0.0, 0.7).angularDistance(quat_exp(Eigen::Vector3d(0.0, 0.0, 0.7))), 1e-14);
  EXPECT_LT(quat_from_rpy(0.4, 0.0, 0.0).angularDistance(quat_exp(Eigen::Vector3d(0.4, 0.0, 0.0))), 1e-14);
  EXPECT_NEAR(quat_exp(Eigen::Vector3d(1e-14, 0.0, 0.0)).norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace conisim
