#include "conisim/planning/grid_map.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace conisim {
namespace {

GridMapParams params3d() {
  GridMapParams p;
  p.planar = false;
  return p;
}

TEST(LocalGridMap, AnOccupiedVoxelIsInflatedByTheRadiusAndNoFurther) {
  LocalGridMap map(params3d());
  const std::vector<Eigen::Vector3f> pts = {Eigen::Vector3f(2.05f, 0.05f, 0.55f)};
  map.build(pts, Eigen::Vector3d(0.0, 0.0, 0.5));
  ASSERT_EQ(map.occupied_voxels().size(), 1u);
  const Eigen::Vector3d c = map.occupied_voxels()[0].cast<double>();
  EXPECT_LT((c - Eigen::Vector3d(2.05, 0.05, 0.55)).norm(), 0.0867);  // within half a voxel diagonal
  // Cell centres within inflation_m (0.3) of the voxel's centre are occupied, beyond are free.
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, -0.3, 0), Eigen::Vector3d(0, 0, 0.3),
                                   Eigen::Vector3d(0.2, 0.2, 0)})
    EXPECT_TRUE(map.occupied(Eigen::Vector3d(c + d))) << d.transpose();
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(0.4, 0, 0), Eigen::Vector3d(0, 0, -0.4), Eigen::Vector3d(0.3, 0.3, 0)})
    EXPECT_FALSE(map.occupied(Eigen::Vector3d(c + d))) << d.transpose();
}

TEST(LocalGridMap, PlanarMapBlocksTheWholeColumnOfAVoxel) {
  LocalGridMap map(GridMapParams{});  // planar by default
  const std::vector<Eigen::Vector3f> pts = {Eigen::Vector3f(2.05f, 0.05f, 0.15f)};
  map.build(pts, Eigen::Vector3d::Zero());
  for (double z : {0.0, 0.5, 1.5, 2.4}) EXPECT_TRUE(map.occupied(Eigen::Vector3d(2.05, 0.05, z))) << z;
  EXPECT_FALSE(map.occupied(Eigen::Vector3d(2.55, 0.05, 1.0)));
}

TEST(LocalGridMap, OutsideTheZRangeIsOccupiedAndBeyondTheBoxIsFree) {
  LocalGridMap map(params3d());
  map.build({}, Eigen::Vector3d::Zero());
  const GridMapParams& p = map.params();
  EXPECT_TRUE(map.occupied(Eigen::Vector3d(0.0, 0.0, p.z_min_m - 0.05)));
  EXPECT_TRUE(map.occupied(Eigen::Vector3d(0.0, 0.0, p.z_max_m + 0.05)));
  EXPECT_FALSE(map.occupied(Eigen::Vector3d(0.0, 0.0, 1.0)));
  EXPECT_FALSE(map.occupied(Eigen::Vector3d(p.half_extent_xy_m + 2.0, 0.0, 1.0)));  // unknown: free
  EXPECT_TRUE(map.occupied(Eigen::Vector3d(std::nan(""), 0.0, 1.0)));
}

TEST(LocalGridMap, RebuildingForgetsThePreviousFrameAndSkipsBadPoints) {
  LocalGridMap map(params3d());
  const std::vector<Eigen::Vector3f> a = {Eigen::Vector3f(1.0f, 1.0f, 1.0f)};
  map.build(a, Eigen::Vector3d::Zero());
  EXPECT_TRUE(map.occupied(Eigen::Vector3d(1.0, 1.0, 1.0)));
  const std::vector<Eigen::Vector3f> b = {Eigen::Vector3f(-1.0f, 0.0f, 1.0f), Eigen::Vector3f(NAN, 0.0f, 0.0f),
                                          Eigen::Vector3f(100.0f, 0.0f, 1.0f)};
  map.build(b, Eigen::Vector3d::Zero());
  EXPECT_FALSE(map.occupied(Eigen::Vector3d(1.0, 1.0, 1.0)));
  EXPECT_TRUE(map.occupied(Eigen::Vector3d(-1.0, 0.0, 1.0)));
  EXPECT_EQ(map.occupied_voxels().size(), 1u);
}

}  // namespace
}  // namespace conisim
