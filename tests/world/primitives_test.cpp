#include "conisim/world/primitives.hpp"

#include <gtest/gtest.h>

#include "conisim/math/rng.hpp"
#include "conisim/math/rotation.hpp"

namespace conisim {
namespace {

std::vector<Primitive> shapes() {
  return {Primitive::cylinder(1.0, 2.0, 0.0, 3.0, 0.4, 0), Primitive::box({-1.0, 0.5, 1.0}, {0.5, 0.2, 0.8}, 0.6, 1),
          Primitive::sphere({0.3, -1.0, 1.5}, 0.7, 2), Primitive::capsule({0.0, 0.0, 1.0}, {1.0, 0.5, 2.0}, 0.1, 3)};
}

TEST(Primitives, SignedDistanceKnownValues) {
  const Primitive c = Primitive::cylinder(0.0, 0.0, 0.0, 3.0, 0.5, 0);
  EXPECT_NEAR(signed_distance(c, {2.0, 0.0, 1.0}), 1.5, 1e-15);
  EXPECT_NEAR(signed_distance(c, {0.0, 0.0, 1.0}), -0.5, 1e-15);                // centre: nearest is the side
  EXPECT_NEAR(signed_distance(c, {0.0, 0.0, 3.25}), 0.25, 1e-15);               // above the cap
  EXPECT_NEAR(signed_distance(c, {0.8, 0.0, 3.4}), 0.5, 1e-15);                 // corner: (0.3, 0.4)
  const Primitive b = Primitive::box({0, 0, 0}, {1.0, 0.5, 0.25}, kPi / 2, 1);  // rotated: x half-size 0.5
  EXPECT_NEAR(signed_distance(b, {1.5, 0.0, 0.0}), 1.0, 1e-12);
  EXPECT_NEAR(signed_distance(b, {0.0, 2.0, 0.0}), 1.0, 1e-12);
  const Primitive cap = Primitive::capsule({0, 0, 0}, {0, 0, 2}, 0.1, 2);
  EXPECT_NEAR(signed_distance(cap, {0.5, 0.0, 1.0}), 0.4, 1e-15);
  EXPECT_NEAR(signed_distance(cap, {0.0, 0.0, 2.5}), 0.4, 1e-15);
}

TEST(Primitives, RayHitsLieOnTheSurfaceAndMissesStayOutside) {
  // Random rays from outside: a hit is on the surface (|sdf| <= 1e-9); the segment before it, and
  // a missing ray, never enter the solid (sampled every 5 mm).
  Rng rng(4, "primitives_test");
  int hits = 0;
  for (const Primitive& s : shapes()) {
    for (int i = 0; i < 2000; ++i) {
      Eigen::Vector3d o = rng.normal3(2.0) + Eigen::Vector3d(0, 0, 1.5);
      if (signed_distance(s, o) <= 0.0) continue;
      const Eigen::Vector3d target =
          bounds(s).lo +
          (bounds(s).hi - bounds(s).lo).cwiseProduct(Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform()));
      const Eigen::Vector3d d = (target - o).normalized();
      double t = 0.0;
      const bool hit = ray_intersect(s, o, d, 20.0, &t);
      const double end = hit ? t : 20.0;
      if (hit) {
        ++hits;
        EXPECT_LT(std::abs(signed_distance(s, o + t * d)), 1e-9) << to_string(s.type);
      }
      for (double u = 0.0; u < end - 1e-6; u += 0.005)
        ASSERT_GT(signed_distance(s, o + u * d), -1e-9) << to_string(s.type);
    }
  }
  EXPECT_GT(hits, 3000);
}

TEST(Primitives, RayFromInsideHitsAtZero) {
  for (const Primitive& s : shapes()) {
    const Eigen::Vector3d inside = s.type == ShapeType::capsule ? s.centre : s.centre;
    double t = 1.0;
    EXPECT_TRUE(ray_intersect(s, inside, Eigen::Vector3d::UnitX(), 10.0, &t)) << to_string(s.type);
    EXPECT_EQ(t, 0.0);
  }
}

TEST(Primitives, BoundsContainTheShape) {
  Rng rng(9, "bounds");
  for (const Primitive& s : shapes()) {
    const Aabb b = bounds(s);
    for (int i = 0; i < 5000; ++i) {
      const Eigen::Vector3d p = rng.normal3(2.0) + Eigen::Vector3d(0, 0, 1.5);
      if (signed_distance(s, p) < 0.0) {
        EXPECT_TRUE((p.array() >= b.lo.array()).all() && (p.array() <= b.hi.array()).all());
      }
    }
  }
}

}  // namespace
}  // namespace conisim
