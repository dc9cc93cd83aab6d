#include "conisim/world/clearance.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "conisim/math/rotation.hpp"

namespace conisim {
namespace {

World mixed_world() {
  RandomForestParams p;
  p.pillars = 200;
  p.rings = 4;
  Rng rng(11, "map");
  World w = generate_random_forest(p, 24, rng);
  w.add(Primitive::box({3.0, 3.0, 1.0}, {0.5, 0.3, 1.0}, 0.4, w.add_obstacle(ShapeType::box, false)));
  w.add(Primitive::sphere({-4.0, 2.0, 1.5}, 0.6, w.add_obstacle(ShapeType::sphere, false)));
  return w;
}

TEST(Clearance, FclEqualsBruteForceAnalyticReference) {
  // 200 pillars, 4 rings (96 capsules), a box and a sphere; 5000 random sphere centres in the
  // map, many of them penetrating. Tolerance 1e-9 m, and the nearest obstacle must agree
  // (unless two are equidistant to that tolerance).
  const World w = mixed_world();
  ClearanceQuery q(w);
  Rng rng(5, "clearance_test");
  int penetrating = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d p(rng.uniform(-13, 13), rng.uniform(-10, 10), rng.uniform(0.2, 2.8));
    int ref_id = -1;
    const double ref = w.brute_force_distance(p, &ref_id) - 0.2;
    const Clearance c = q.sphere(p, 0.2);
    ASSERT_NEAR(c.distance_m, ref, 1e-9) << "at " << p.transpose();
    if (c.obstacle != ref_id) {
      int id2;
      (void)id2;
      double other = std::numeric_limits<double>::infinity();
      for (const Primitive& s : w.primitives())
        if (s.obstacle == c.obstacle) other = std::min(other, signed_distance(s, p) - 0.2);
      EXPECT_NEAR(other, ref, 1e-9);
    }
    penetrating += ref < 0.0;
  }
  EXPECT_GT(penetrating, 100);
}

TEST(Clearance, EmptyWorldIsInfinitelyClear) {
  const World w;
  ClearanceQuery q(w);
  EXPECT_TRUE(std::isinf(q.sphere({0, 0, 1}, 0.2).distance_m));
  EXPECT_FALSE(q.box_collides({1, 1, 1}, {0, 0, 0}, Eigen::Quaterniond::Identity()));
}

TEST(Clearance, UgvBoxCollidesOnlyWhenOverlapping) {
  World w;
  w.add(Primitive::cylinder(2.0, 0.0, 0.0, 3.0, 0.3, w.add_obstacle(ShapeType::cylinder, false)));
  ClearanceQuery q(w);
  const Eigen::Vector3d size(0.6, 0.45, 0.3);
  int id = -5;
  EXPECT_FALSE(q.box_collides(size, {1.35, 0.0, 0.15}, Eigen::Quaterniond::Identity(), &id));  // 5 cm gap
  EXPECT_TRUE(q.box_collides(size, {1.45, 0.0, 0.15}, Eigen::Quaterniond::Identity(), &id));   // 5 cm overlap
  EXPECT_EQ(id, 0);
  // Rotated by 90 deg the box is only 0.225 m deep along x.
  const Eigen::Quaterniond yaw90(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_FALSE(q.box_collides(size, {1.45, 0.0, 0.15}, yaw90));
}

TEST(Clearance, OctreeWorldAgreesWithPrimitivesWithinAVoxel) {
  RandomForestParams p;
  p.pillars = 30;
  p.size_xy_m = Eigen::Vector2d(8, 8);
  Rng rng(3, "map");
  const World prim = generate_random_forest(p, 24, rng);
  World oct;
  oct.set_octree(std::shared_ptr<const octomap::OcTree>(voxelize(prim, 0.1).release()));
  ClearanceQuery qp(prim), qo(oct);
  Rng probe(8);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d x(probe.uniform(-4, 4), probe.uniform(-4, 4), probe.uniform(0.3, 2.7));
    const double a = qp.sphere(x, 0.2).distance_m, b = qo.sphere(x, 0.2).distance_m;
    EXPECT_NEAR(a, b, 0.1 * std::sqrt(3.0)) << x.transpose();  // voxel diagonal
  }
}

}  // namespace
}  // namespace conisim
