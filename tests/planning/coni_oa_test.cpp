#include "conisim/planning/coni_oa.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <iostream>

#include "conisim/dynamics/noninertial_model.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/math/rotation.hpp"

namespace conisim {
namespace {

/// A point drawn uniformly in the box [lo, hi], one draw per coordinate: z, then y, then x. Draws
/// written as a call's arguments are evaluated in an unspecified order (GCC takes the last first,
/// clang the first), which gave each compiler other test cases; z, y, x is the order the GCC-built
/// suite drew in.
Eigen::Vector3d uniform_point(Rng& rng, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double z = rng.uniform(lo.z(), hi.z()), y = rng.uniform(lo.y(), hi.y()), x = rng.uniform(lo.x(), hi.x());
  return {x, y, z};
}

TEST(ConiOa, BasisIsSymmetricOrthonormalAndAlignedWithR) {
  Rng rng(3, "basis");
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d r = rng.normal3(1.0) * std::exp(rng.normal());
    const Eigen::Matrix3d E = basis_matrix(r);
    EXPECT_LT((E - E.transpose()).norm(), 1e-12);
    EXPECT_LT((E.transpose() * E - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    const Eigen::Vector3d e = E * Eigen::Vector3d::UnitX();
    EXPECT_LT(e.cross(r.normalized()).norm(), 1e-12);
    EXPECT_GT(r.dot(e), 0.0);
  }
}

TEST(ConiOa, EigenvaluesEqualTheirFormulas) {
  const double s2 = std::sqrt(0.5);
  const double r[] = {0.0, 0.5, 1.0, 2.0, 3.0};
  const double lr[] = {1.0, s2, 0.0, -1.0, -1.0};           // Eq. 8
  const double lt[] = {1.0, 1.0 + s2, 2.0, 2.0 * s2, 1.0};  // Eq. 10
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(lambda_r(r[i], false), lr[i], 1e-15) << r[i];
    EXPECT_NEAR(lambda_r(r[i], true), -lr[i], 1e-15) << r[i];
    EXPECT_NEAR(lambda_t(r[i]), lt[i], 1e-15) << r[i];
  }
}

/// Eqs. 8-12 written out again, independently, to check modulation_matrix.
Eigen::Matrix3d expected_modulation(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double c) {
  const double rn = r.norm();
  double l_r = rn < 2.0 ? std::cos(kPi / 2 * rn) : -1.0;
  if (r.dot(v) > 0.0 && rn > 1.0) l_r = -l_r;
  const double l_t = rn < 1.0 ? 1.0 + std::sin(kPi / 2 * rn) : 2.0 * std::sin(kPi / (2.0 * rn));
  const double p = std::min(1.0, 1.0 / rn);
  const double s = std::pow(std::max(0.0, r.dot(v) / (rn * v.norm())), c);
  const double sg = s > 0.0 ? 1.0 : 0.0;
  const double lt2 = p * s + (1 - p * s) * l_t;
  const double lr2 = sg * p * lt2 + (1 - sg * p) * l_r;
  const Eigen::Matrix3d E = basis_matrix(r);
  return E * Eigen::Vector3d(lr2, lt2, lt2).asDiagonal() * E.transpose();
}

TEST(ConiOa, ModulationFollowsEqs8To12IncludingTheSignFlip) {
  ConiOaParams p;
  Rng rng(5, "modulation");
  int flips = 0;
  for (int i = 0; i < 500; ++i) {
    const double length = rng.uniform(0.05, 1.6);  // drawn first: GCC's order for the operands of *
    const Eigen::Vector3d r = rng.normal3(1.0) * length;
    const Eigen::Vector3d v = rng.normal3(1.0);
    EXPECT_LT((modulation_matrix(p, r, v) - expected_modulation(r, v, 2.0)).norm(), 1e-12);
    flips += r.dot(v) > 0.0 && r.norm() > 1.0;
  }
  EXPECT_GT(flips, 50);
  // Approaching head-on (no tail blend), |r| = 1.5: the normal component reverses, tangential grows.
  const Eigen::Vector3d r(1.5, 0.0, 0.0), v(-1.0, 0.0, 0.0);
  const Eigen::Vector3d vm = modulation_matrix(p, r, v) * v;
  EXPECT_NEAR(vm.x(), std::sqrt(0.5), 1e-12);  // lambda_r = cos(3 pi / 4) = -0.707: reversed
}

TEST(ConiOa, ModulationHasFullRankAwayFromTheUnitShell) {
  ConiOaParams p;
  const Eigen::Vector3d v(-1.0, 0.3, 0.0);  // approaching: no tail blend towards the identity
  for (double rn : {0.3, 0.7, 1.5, 3.0}) {
    const Eigen::Matrix3d M = modulation_matrix(p, Eigen::Vector3d(rn, 0.0, 0.0), v);
    EXPECT_GT(std::abs(M.determinant()), 1e-3) << rn;
  }
  EXPECT_NEAR(lambda_r(1.0, false), 0.0, 1e-15);  // on the shell the normal component vanishes
  EXPECT_EQ(modulation_matrix(p, Eigen::Vector3d::Zero(), v), Eigen::Matrix3d::Identity());
}

TEST(ConiOa, TailEffectLeavesTheVelocityWhenMovingAway) {
  ConiOaParams p;
  for (double rn : {0.2, 0.6, 1.0}) {
    const Eigen::Vector3d r(0.0, rn, 0.0), v(0.0, 0.8, 0.0);  // moving straight away from the obstacle
    EXPECT_LT((modulation_matrix(p, r, v) * v - v).norm(), 1e-12) << rn;
  }
}

Observation observation_at(const Eigen::Vector3d& p, std::vector<Eigen::Vector3f> points) {
  Observation o;
  o.x_hat.p_NB_N = p;
  o.n_hat = inertial_noninertial(9.81);
  o.points_N = std::move(points);
  return o;
}

/// Plans from `start` to `goal` in the world frame around `points`.
PlanSummary plan_from(const ConiOaParams& p, const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                      std::vector<Eigen::Vector3f> points, ReferenceTrajectory* traj) {
  ConiOaPlanner planner(p);
  const Observation obs = observation_at(start, std::move(points));
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = goal;
  return planner.plan(in, traj);
}

TEST(ConiOa, BendsAroundAClusterAheadAndKeepsClear) {
  // A spherical cluster of 400 points (radius 0.3 m) between the UAV and its goal, slightly off
  // the line so the symmetric saddle is not hit exactly. World frame (inertial N).
  std::vector<Eigen::Vector3f> cluster;
  Rng rng(7, "cluster");
  const Eigen::Vector3d c(2.0, 0.05, 1.0);
  for (int i = 0; i < 400; ++i) cluster.push_back((c + 0.3 * rng.normal3(1.0).normalized()).cast<float>());
  ConiOaParams p;
  p.horizon = 60;
  // Weights scale with the point count: with 400 points, D_scal = 0.05 m keeps the summed raw
  // weight below 1 (|r| small) beyond about 1 m, and w_max = 4 lets |r| pass 1 only within about
  // 0.5 m of the cluster (the calibration of the defaults for LiDAR frames is separate work).
  p.d_scal_m = 0.05;
  p.w_max = 4.0;
  ReferenceTrajectory traj;
  ASSERT_EQ(plan_from(p, {0.0, 0.0, 1.0}, {4.0, 0.0, 1.0}, cluster, &traj).status, PlanStatus::ok);
  double closest = 1e9;
  for (const auto& rp : traj.points)
    for (const auto& q : cluster) closest = std::min(closest, (rp.p_NB_N - q.cast<double>()).norm());
  RecordProperty("closest_m", std::to_string(closest));
  EXPECT_GT(closest, p.robot_radius_m);
  EXPECT_GT(traj.points.back().p_NB_N.x(), 2.5);  // it got past the cluster
  double max_lateral = 0.0;
  for (const auto& rp : traj.points) max_lateral = std::max(max_lateral, std::abs(rp.p_NB_N.y()));
  EXPECT_GT(max_lateral, 0.3);  // it went around, not through
}

TEST(ConiOa, WorldFrameStraightUnobstructedFlightIsLevel) {
  ReferenceTrajectory traj;
  EXPECT_EQ(plan_from(ConiOaParams{}, {0.0, 0.0, 1.0}, {20.0, 0.0, 1.0}, {}, &traj).status, PlanStatus::unmodulated);
  ASSERT_EQ(traj.points.size(), 20u);
  for (std::size_t i = 0; i < traj.points.size(); ++i) {
    const auto& rp = traj.points[i];
    EXPECT_NEAR(rp.v_NB_N.x(), 1.0, 1e-12);  // bound(): unit speed towards the goal
    EXPECT_NEAR(rp.p_NB_N.x(), 0.1 * (i + 1), 1e-12);
    EXPECT_LT(rp.q_NB.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);  // zero acceleration: level
    EXPECT_EQ(rp.u, Eigen::Vector4d(9.81, 0, 0, 0));
  }
}

TEST(ConiOa, ConeLimitClipsAnExtremeAcceleration) {
  ConiOaParams p;
  const Eigen::Quaterniond q = reference_attitude(p, Eigen::Vector3d(100.0, 0.0, 0.0), Eigen::Vector3d::Zero(),
                                                  Eigen::Vector3d::Zero(), inertial_noninertial(9.81));
  const Eigen::Vector3d z = q * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::atan2(z.z(), std::hypot(z.x(), z.y())), deg2rad(p.theta_low_deg), 1e-12);
  EXPECT_GT(z.x(), 0.0);
  // A moderate acceleration is not clipped: z is along a + g.
  const Eigen::Quaterniond q2 = reference_attitude(p, Eigen::Vector3d(2.0, 0.0, 0.0), Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d::Zero(), inertial_noninertial(9.81));
  EXPECT_LT(((q2 * Eigen::Vector3d::UnitZ()) - Eigen::Vector3d(2.0, 0.0, 9.81).normalized()).norm(), 1e-12);
}

TEST(ConiOa, NonInertialTermsEnterTheThrustDirection) {
  // Hovering at a fixed point in a frame spinning at w: the thrust must supply the centripetal
  // acceleration, so z tilts towards the axis (Eq. 15 with Omega).
  ConiOaParams p;
  Eigen::Matrix<double, 9, 1> n = inertial_noninertial(9.81);
  n[5] = 1.0;  // Omega_z = 1 rad/s
  const Eigen::Vector3d pos(2.0, 0.0, 1.0);
  const Eigen::Quaterniond q = reference_attitude(p, Eigen::Vector3d::Zero(), pos, Eigen::Vector3d::Zero(), n);
  const Eigen::Vector3d z = q * Eigen::Vector3d::UnitZ();
  // t = Omega x (Omega x p) + a_IMU = (-2, 0, 0) + (0, 0, 9.81).
  EXPECT_LT((z - Eigen::Vector3d(-2.0, 0.0, 9.81).normalized()).norm(), 1e-12);
}

TEST(ConiOa, QuaternionSignStaysContinuous) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 50; ++i) pts.emplace_back(1.5f, -0.5f + 0.02f * i, 1.0f);  // a short wall
  ConiOaParams p;
  p.horizon = 40;
  ReferenceTrajectory traj;
  plan_from(p, {0.0, 0.1, 1.0}, {3.0, 0.0, 1.0}, pts, &traj);
  for (std::size_t i = 1; i < traj.points.size(); ++i) EXPECT_GE(traj.points[i].q_NB.dot(traj.points[i - 1].q_NB), 0.0);
}

}  // namespace
}  // namespace conisim

#include "conisim/planning/factory.hpp"

namespace conisim {
namespace {

TEST(Planners, PointMassAblationSharesTheFieldButNotTheAttitude) {
  // Same positions and velocities as CoNi-OA; attitude level instead of from Eq. 15.
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 50; ++i) pts.emplace_back(1.5f, -0.5f + 0.02f * i, 1.0f);
  Observation obs;
  obs.x_hat.p_NB_N = Eigen::Vector3d(0.0, 0.1, 1.0);
  obs.n_hat = inertial_noninertial(9.81);
  obs.points_N = pts;
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = Eigen::Vector3d(3.0, 0.0, 1.0);
  ConiOaParams p;
  p.d_scal_m = 0.05;
  p.w_max = 4.0;
  ReferenceTrajectory a, b;
  ConiOaPlanner(p, true).plan(in, &a);
  ConiOaPlanner(p, false).plan(in, &b);
  double tilt = 0.0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].p_NB_N, b.points[i].p_NB_N);
    EXPECT_EQ(a.points[i].v_NB_N, b.points[i].v_NB_N);
    EXPECT_TRUE(b.points[i].q_NB.isApprox(Eigen::Quaterniond::Identity()));
    tilt = std::max(tilt, a.points[i].q_NB.angularDistance(Eigen::Quaterniond::Identity()));
  }
  EXPECT_GT(tilt, 0.05);  // CoNi-OA tilts to realise the avoidance acceleration
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

TEST(ConiOa, SimdPathMatchesTheDoubleReference) {
  // 4000 points around pillars, 200 query positions (some inside the robot sphere of a point, so
  // the shift rule fires): float SIMD within 1e-5 relative of the double path.
  Rng rng(13, "simd");
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 4000; ++i) {
    const double a = rng.uniform(0.0, 2.0 * kPi);
    const Eigen::Vector3d c = uniform_point(rng, {1, -4, 0}, {8, 4, 3});
    pts.emplace_back(static_cast<float>(c.x() + 0.3 * std::cos(a)), static_cast<float>(c.y() + 0.3 * std::sin(a)),
                     static_cast<float>(c.z()));
  }
  PointsSoA soa;
  soa.assign(pts, Eigen::Vector3d(4.0, 0.0, 1.0));
  for (const ConiOaParams& p :
       {ConiOaParams{},
        [] {
          ConiOaParams q;
          q.d_scal_m = 0.05;
          q.w_max = 4.0;
          return q;
        }(),
        [] {  // a floor above the 5 cm near band: the least D_o then comes from every point, not the near blocks
          ConiOaParams q;
          q.min_distance_m = 0.08;
          return q;
        }()}) {
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector3d xi = k % 20 == 0 ? pts[k].cast<double>() + Eigen::Vector3d(0.05, 0, 0)
                                             : uniform_point(rng, {0, -4, 0.5}, {9, 4, 2.5});
      const Eigen::Vector3d a = reference_direction(p, xi, pts), b = reference_direction_simd(p, xi, soa);
      ASSERT_LT((a - b).norm(), 1e-5 * std::max(a.norm(), 1e-3))
          << k << ": " << a.transpose() << " vs " << b.transpose();
    }
  }
}

// Point counts that are not whole 16-point chunks or 512-point blocks, queries at the points'
// origin (where the zero padding of PointsSoA would sit inside the robot sphere if it counted),
// near a point (the exact near terms and the floor shift) and anywhere in the cloud.
TEST(ConiOa, SimdPathMatchesTheDoubleReferenceForEveryChunkTail) {
  Rng rng(17, "simd_tails");
  ConiOaParams p;
  for (const int n : {1, 5, 15, 17, 31, 511, 513, 1029}) {
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < n; ++i) pts.emplace_back(uniform_point(rng, {-3, -3, 0}, {3, 3, 2}).cast<float>());
    const Eigen::Vector3d origin(0.2, -0.1, 1.0);
    PointsSoA soa;
    soa.assign(pts, origin);
    ASSERT_EQ(soa.size(), static_cast<std::size_t>(n));
    for (int k = 0; k < 60; ++k) {
      const Eigen::Vector3d xi =
          k == 0   ? origin
          : k < 10 ? pts[static_cast<std::size_t>(k) % pts.size()].cast<double>() + Eigen::Vector3d(0.03 * k, 0.0, 0.0)
                   : uniform_point(rng, {-3, -3, 0}, {3, 3, 2});
      for (bool planar : {true, false}) {
        p.planar = planar;
        double wa = 0.0, wb = 0.0;
        Eigen::Vector3d ca, cb;
        const Eigen::Vector3d a = reference_direction(p, xi, pts, &wa, &ca);
        const Eigen::Vector3d b = reference_direction_simd(p, xi, soa, &wb, &cb);
        // Float rounding is relative to the terms' magnitudes, not to r: in a uniform cloud the
        // unit directions cancel (|r| down to a few % of their weighted sum), so the scale is
        // S = sum w_o normalised as r is (Eq. 6); for a pillar ahead S is about |r|.
        const double scale = wa / std::max(1.0, std::min(wa, p.w_max));
        ASSERT_LT((a - b).norm(), 1e-5 * std::max(scale, 1e-3)) << n << " points, query " << k << ", |r| " << a.norm();
        ASSERT_LT(std::abs(wa - wb), 1e-5 * std::max(wa, 1e-3)) << n << " points, query " << k;
        ASSERT_LT((ca - cb).norm(), 1e-5 * std::max(ca.norm(), 1.0)) << n << " points, query " << k;
      }
    }
  }
}

// The Eq. 5-7 kernel at every vector level this CPU runs against the baseline, bit for bit: r, the
// raw weight sum and the weighted centroid, planar and 3D, over counts with every kind of tail,
// then whole plans (all 20 reference points) of CoNi-OA and coni_oa_dynamic.
TEST(ConiOa, EveryVectorLevelGivesTheBaselinesBits) {
  auto same = [](const auto& a, const auto& b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  Rng rng(23, "simd_levels");
  for (int l = 1; l <= static_cast<int>(SimdLevel::avx512); ++l) {
    const auto level = static_cast<SimdLevel>(l);
    if (l > static_cast<int>(cpu_simd_level())) {
      std::cout << "[ SKIPPED  ] " << to_string(level) << ": this CPU cannot run it\n";
      continue;
    }
    for (const int n : {0, 1, 16, 33, 512, 700, 4000}) {
      std::vector<Eigen::Vector3f> pts;
      for (int i = 0; i < n; ++i) pts.emplace_back(uniform_point(rng, {-4, -4, 0}, {4, 4, 3}).cast<float>());
      PointsSoA narrow, wide;
      narrow.assign(pts, Eigen::Vector3d(0.0, 0.0, 1.0));
      wide.assign(pts, Eigen::Vector3d(0.0, 0.0, 1.0));
      narrow.simd = SimdLevel::baseline;
      wide.simd = level;
      for (int k = 0; k < 50; ++k)
        for (bool planar : {true, false}) {
          ConiOaParams p;
          p.planar = planar;
          const Eigen::Vector3d xi =
              n > 0 && k % 5 == 0
                  ? pts[static_cast<std::size_t>(k) % pts.size()].cast<double>() + Eigen::Vector3d(0.02, 0.01, 0.0)
                  : uniform_point(rng, {-4, -4, 0}, {4, 4, 3});
          double wa = 0.0, wb = 0.0;
          Eigen::Vector3d ca, cb;
          const Eigen::Vector3d a = reference_direction_simd(p, xi, narrow, &wa, &ca);
          const Eigen::Vector3d b = reference_direction_simd(p, xi, wide, &wb, &cb);
          ASSERT_TRUE(same(a, b) && same(wa, wb) && same(ca, cb))
              << to_string(level) << ", " << n << " points, query " << k << ": " << a.transpose() << " vs "
              << b.transpose();
          const Eigen::Vector3d a2 = reference_direction_simd(p, xi, narrow),
                                b2 = reference_direction_simd(p, xi, wide);
          ASSERT_TRUE(same(a2, b2)) << to_string(level) << ", " << n << " points, query " << k << ", no centroid";
        }
    }
  }
  for (const bool dynamic : {false, true}) {
    Rng forest(5);
    const std::optional<DynamicFieldParams> dyn = dynamic ? std::optional(DynamicFieldParams{}) : std::nullopt;
    ConiOaPlanner narrow(ConiOaParams{}, true, dyn), wide(ConiOaParams{}, true, dyn);
    narrow.set_simd_level(SimdLevel::baseline);
    wide.set_simd_level(cpu_simd_level());
    Observation obs;
    obs.x_hat.p_NB_N = Eigen::Vector3d(0.0, 0.0, 1.0);
    obs.n_hat = inertial_noninertial(9.81);
    for (int k = 0; k < 3001; ++k)
      obs.points_N.emplace_back(uniform_point(forest, {-5, -5, 0}, {5, 5, 2}).cast<float>());
    PlannerInput in;
    in.observation = &obs;
    in.goal_N = Eigen::Vector3d(4.0, 1.0, 1.0);
    ReferenceTrajectory a, b;
    narrow.plan(in, &a);
    wide.plan(in, &b);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      EXPECT_TRUE(same(a.points[i].p_NB_N, b.points[i].p_NB_N) && same(a.points[i].v_NB_N, b.points[i].v_NB_N) &&
                  same(a.points[i].u, b.points[i].u))
          << (dynamic ? "coni_oa_dynamic" : "coni_oa") << ", point " << i;
      EXPECT_TRUE(same(a.points[i].q_NB.coeffs(), b.points[i].q_NB.coeffs())) << "point " << i;
    }
  }
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

TEST(ConiOaExtensions, EscapeFadesInAlongRAndIsOffByDefault) {
  ConiOaParams p;
  const Eigen::Vector3d r(0.0, 0.6, 0.0);                            // |r| < 1: a partly cancelling set of points
  EXPECT_EQ(escape_velocity(p, r, 100.0), Eigen::Vector3d::Zero());  // escape_speed_mps = 0: Eq. 13 as printed
  p.escape_speed_mps = 2.0;
  EXPECT_EQ(escape_velocity(p, r, p.escape_onset), Eigen::Vector3d::Zero());
  const double mid = 0.5 * (p.escape_onset + p.w_max);
  EXPECT_TRUE(escape_velocity(p, r, mid).isApprox(Eigen::Vector3d(0.0, 0.5 * 2.0 * 0.6, 0.0), 1e-12));
  EXPECT_TRUE(escape_velocity(p, r, 2.0 * p.w_max).isApprox(Eigen::Vector3d(0.0, 2.0 * 0.6, 0.0), 1e-12));
  const Eigen::Vector3d r_close(0.0, 0.0, 1.6);  // |r| > 1: a unit direction, full speed
  EXPECT_TRUE(escape_velocity(p, r_close, p.w_max).isApprox(Eigen::Vector3d(0.0, 0.0, 2.0), 1e-12));
}

TEST(ConiOaExtensions, AtAGoalAtRestOnlyTheEscapeMovesTheUavAwayFromPoints) {
  // The UAV on its goal, a wall of points 0.45 m ahead (x): the published field stays put
  // (v_init = 0, M v_init = 0); with the escape it backs away, and its normal velocity survives
  // the modulation (Eq. 9's sign flip keeps velocities along r).
  std::vector<Eigen::Vector3f> wall;
  for (int i = -10; i <= 10; ++i)
    for (int k = -10; k <= 10; ++k) wall.emplace_back(1.45f, 0.05f * i, 1.0f + 0.05f * k);
  const Eigen::Vector3d start(1.0, 0.0, 1.0);
  ConiOaParams p;
  ReferenceTrajectory published, escaping;
  ASSERT_EQ(plan_from(p, start, start, wall, &published).status, PlanStatus::ok);
  for (const auto& rp : published.points) EXPECT_LT((rp.p_NB_N - start).norm(), 1e-9);
  p.escape_speed_mps = 2.0;
  ASSERT_EQ(plan_from(p, start, start, wall, &escaping).status, PlanStatus::ok);
  EXPECT_LT(escaping.points.front().v_NB_N.x(), -0.1);
  EXPECT_LT(escaping.points.back().p_NB_N.x(), start.x() - 0.1);
  EXPECT_LT(std::abs(escaping.points.back().p_NB_N.y()), 1e-6);  // straight back: the wall is symmetric
}

TEST(ConiOaExtensions, TaskTrajectoryGoalsWithFeedForwardTrackAMovingGoalWithoutLag) {
  // No points: the goal of step i is the task trajectory's point at t + (i + 1) dt, here a line
  // at 0.5 m/s through the UAV's position. Fed forward, the reference lies on it; without, it lags
  // by v / k_p at most (the proportional field's steady lag).
  const Eigen::Vector3d start(0.0, 0.0, 1.0), v(0.5, 0.0, 0.0);
  ConiOaParams p;
  std::vector<ReferencePoint> task(static_cast<std::size_t>(p.horizon));
  for (int i = 0; i < p.horizon; ++i) {
    task[static_cast<std::size_t>(i)].p_NB_N = start + (i + 1) * p.dt_s * v;
    task[static_cast<std::size_t>(i)].v_NB_N = v;
  }
  const Observation obs = observation_at(start, {});
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = start;
  in.goal_v_N = v;
  in.task_N = task;
  for (bool ff : {true, false}) {
    p.task_feedforward = ff;
    ConiOaPlanner planner(p);
    ReferenceTrajectory traj;
    EXPECT_EQ(planner.plan(in, &traj).status, PlanStatus::unmodulated);
    const double lag = (task.back().p_NB_N - traj.points.back().p_NB_N).norm();
    if (ff) {
      EXPECT_LT(lag, 1e-9);
      EXPECT_TRUE(traj.points.back().v_NB_N.isApprox(v, 1e-9));
    } else {
      EXPECT_GT(lag, 0.5 * v.norm() / p.k_p);
      EXPECT_LT(lag, v.norm() / p.k_p + 1e-9);
    }
  }
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

TEST(ConiOaExtensions, PlanarReferenceDirectionIgnoresWhereAPillarIsSeenVertically) {
  // A pillar 1 m ahead seen only below the UAV (the inverted Mid-360's view from 0.8 m): the 3D r
  // leans upwards; the planar r is horizontal and points straight back from the pillar.
  std::vector<Eigen::Vector3f> seen;
  for (int k = 0; k < 16; ++k)
    for (int a = -4; a <= 4; ++a)
      seen.emplace_back(1.0f + 0.3f * (1.0f - std::cos(0.2f * a)), 0.3f * std::sin(0.2f * a), 0.05f * k);
  const Eigen::Vector3d xi(-0.3, 0.0, 0.8);
  ConiOaParams p;
  p.planar = false;
  const Eigen::Vector3d r3 = reference_direction(p, xi, seen);
  p.planar = true;
  const Eigen::Vector3d r2 = reference_direction(p, xi, seen);
  EXPECT_GT(r3.z() / r3.norm(), 0.2);
  EXPECT_EQ(r2.z(), 0.0);
  EXPECT_LT(r2.x(), 0.0);
  EXPECT_NEAR(r2.y() / r2.norm(), 0.0, 1e-6);
  PointsSoA soa;  // the vectorised path agrees
  soa.assign(seen, xi);
  EXPECT_TRUE(reference_direction_simd(p, xi, soa).isApprox(r2, 1e-5));
}

TEST(ConiOaOptions, TheSpeedCapBoundsEveryReferenceVelocityInAnEmptyField) {
  // No points: M = I, so every v_ref is bound(v_init), whose norm is the cap far from the goal.
  for (double cap : {1.0, 2.0}) {
    ConiOaParams p;
    p.speed_cap_mps = cap;
    ReferenceTrajectory traj;
    plan_from(p, Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(50.0, 0.0, 1.0), {}, &traj);
    for (const ReferencePoint& rp : traj.points) EXPECT_NEAR(rp.v_NB_N.norm(), cap, 1e-12) << "cap " << cap;
  }
}

TEST(ConiOaOptions, PaperFormRestoresEveryPublishedChoiceAndKeepsTheUnpublishedValues) {
  ConiOaParams p;
  p.task_feedforward = true, p.escape_speed_mps = 4.0, p.planar = true, p.speed_cap_mps = 2.5;
  p.paper_form = true;
  const ConiOaParams q = effective_params(p);
  EXPECT_FALSE(q.task_feedforward);
  EXPECT_EQ(q.escape_speed_mps, 0.0);
  EXPECT_FALSE(q.planar);
  EXPECT_EQ(q.speed_cap_mps, 1.0);
  EXPECT_EQ(q.d_scal_m, p.d_scal_m);
  EXPECT_EQ(q.w_max, p.w_max);
  EXPECT_EQ(q.k_p, p.k_p);
  p.paper_form = false;
  EXPECT_TRUE(effective_params(p).planar);  // off: the parameters as given
}

}  // namespace
}  // namespace conisim
