// coni_oa_dynamic (docs/coni_oa_dynamic.md): the obstacle velocity field in N from N's twist, the
// weighted centroid it is evaluated at, the cloud's rigid motion over the horizon, and the
// moving-obstacle form of the modulation.
#include <gtest/gtest.h>

#include <cstring>

#include "conisim/dynamics/noninertial_model.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/math/rotation.hpp"
#include "conisim/planning/coni_oa.hpp"
#include "conisim/planning/factory.hpp"

namespace conisim {
namespace {

std::vector<Eigen::Vector3f> pillar_cloud(Rng& rng, const Eigen::Vector2d& c, double radius, int n) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < n; ++i) {
    const double a = rng.uniform(0.0, 2.0 * kPi);
    pts.emplace_back(static_cast<float>(c.x() + radius * std::cos(a)), static_cast<float>(c.y() + radius * std::sin(a)),
                     static_cast<float>(rng.uniform(0.0, 2.0)));
  }
  return pts;
}

/// sum w_o xi_o / sum w_o with Eq. 7's weights and FOA's floor shift, written out again.
Eigen::Vector3d brute_force_centroid(const ConiOaParams& p, const Eigen::Vector3d& xi,
                                     const std::vector<Eigen::Vector3f>& pts) {
  auto d_of = [&](const Eigen::Vector3f& q) {
    Eigen::Vector3d d = xi - q.cast<double>();
    if (p.planar) d.z() = 0.0;
    return d.norm() - p.robot_radius_m;
  };
  double d_min = 1e300;
  for (const auto& q : pts) d_min = std::min(d_min, d_of(q));
  const double shift = d_min < p.min_distance_m ? p.min_distance_m - d_min : 0.0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  double w_sum = 0.0;
  for (const auto& q : pts) {
    const double w = std::pow(p.d_scal_m / (d_of(q) + shift), p.power_s);
    s += w * q.cast<double>(), w_sum += w;
  }
  return s / w_sum;
}

TEST(ConiOaDynamic, WeightedCentroidIsTheEq7MeanOfThePointsOnBothKernels) {
  // Two pillars, 3000 points; queries far, near and inside the robot sphere (the floor shift).
  // Double kernel within 1e-9 m of the brute force; float SIMD kernel within 1e-5 m.
  Rng rng(21, "centroid");
  std::vector<Eigen::Vector3f> pts = pillar_cloud(rng, {3.0, 0.5}, 0.3, 1500);
  const auto second = pillar_cloud(rng, {5.0, -1.0}, 0.25, 1500);
  pts.insert(pts.end(), second.begin(), second.end());
  PointsSoA soa;
  soa.assign(pts, Eigen::Vector3d(1.0, 0.0, 0.5));
  for (const bool planar : {true, false}) {
    ConiOaParams p;
    p.planar = planar;
    for (int k = 0; k < 100; ++k) {
      const Eigen::Vector3d xi = k % 10 == 0
                                     ? pts[k].cast<double>() + Eigen::Vector3d(0.05, 0.0, 0.0)
                                     : Eigen::Vector3d(rng.uniform(0, 7), rng.uniform(-3, 3), rng.uniform(0, 2));
      Eigen::Vector3d c_double, c_simd;
      reference_direction(p, xi, pts, nullptr, &c_double);
      reference_direction_simd(p, xi, soa, nullptr, &c_simd);
      const Eigen::Vector3d expected = brute_force_centroid(p, xi, pts);
      ASSERT_LT((c_double - expected).norm(), 1e-9) << k;
      ASSERT_LT((c_simd - expected).norm(), 1e-5) << k;
    }
  }
  // Without points the centroid is the query itself (the velocity there is then irrelevant: r = 0, M = I).
  Eigen::Vector3d c;
  reference_direction(ConiOaParams{}, Eigen::Vector3d(1, 2, 3), {}, nullptr, &c);
  EXPECT_EQ(c, Eigen::Vector3d(1, 2, 3));
}

TEST(ConiOaDynamic, TheWeightedMeanVelocityIsTheVelocityAtTheWeightedCentroid) {
  // The static-point field is affine in xi_o, so one evaluation at the centroid replaces n.
  Rng rng(22, "affine");
  const std::vector<Eigen::Vector3f> pts = pillar_cloud(rng, {2.0, 0.3}, 0.3, 500);
  const ConiOaParams p;
  const Eigen::Vector3d xi(0.8, 0.1, 0.5), v_N(1.5, 0.02, 0.0), omega_N(0.01, -0.02, 0.7);
  Eigen::Vector3d c;
  reference_direction(p, xi, pts, nullptr, &c);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double w_sum = 0.0;
  for (const auto& q : pts) {
    const double w = std::pow(p.d_scal_m / ((xi - q.cast<double>()).head<2>().norm() - p.robot_radius_m), 2.0);
    mean += w * static_point_velocity(v_N, omega_N, q.cast<double>()), w_sum += w;
  }
  EXPECT_LT((mean / w_sum - static_point_velocity(v_N, omega_N, c)).norm(), 1e-9);
}

TEST(ConiOaDynamic, FramePredictionCarriesAWorldFixedPointAsTheTwistDoes) {
  // x' = -(v + Omega x x) integrated by RK4 (1e-4 s steps) against R^T (x0 - p) from the SE(3)
  // exponential, over 2 s; and the prediction's time derivative (central differences, h = 1e-5 s)
  // against static_point_velocity at every point of the way. Twists above and below the series
  // switch (1e-4 rad).
  for (const Eigen::Vector3d& omega :
       {Eigen::Vector3d(0.02, -0.03, 1.2), Eigen::Vector3d(0.0, 0.0, 2e-5), Eigen::Vector3d(0.0, 0.0, 0.0)}) {
    const Eigen::Vector3d v(1.5, -0.1, 0.05), x0(2.0, 0.7, 1.1);
    auto f = [&](const Eigen::Vector3d& x) { return static_point_velocity(v, omega, x); };
    auto predicted = [&](double t) {
      const FramePrediction fp = predict_frame(v, omega, t);
      return Eigen::Vector3d(fp.R.transpose() * (x0 - fp.p));
    };
    Eigen::Vector3d x = x0;
    const double h = 1e-4;
    for (int i = 1; i <= 20000; ++i) {
      const Eigen::Vector3d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      if (i % 2000 == 0) {
        const double t = i * h;
        ASSERT_LT((predicted(t) - x).norm(), 1e-9) << "omega " << omega.transpose() << ", t " << t;
        const double e = 1e-5;
        const Eigen::Vector3d fd = (predicted(t + e) - predicted(t - e)) / (2.0 * e);
        ASSERT_LT((fd - f(predicted(t))).norm(), 1e-6) << "omega " << omega.transpose() << ", t " << t;
      }
    }
    const FramePrediction fp = predict_frame(v, omega, 0.7);
    EXPECT_LT((fp.R.transpose() * fp.R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  }
}

Observation observation(const Eigen::Vector3d& p_NB_N, std::vector<Eigen::Vector3f> pts, double v_x,
                        const Eigen::Vector3d& omega_N) {
  Observation o;
  o.t_s = 3.0;
  o.x_hat.p_NB_N = p_NB_N;
  o.n_hat = inertial_noninertial(9.81);
  o.n_hat.segment<3>(3) = omega_N;
  o.points_N = std::move(pts);
  o.points_time_s = 2.95;
  o.frame_seq = 30;
  o.odom.valid = true;
  o.odom.v_x_mps = v_x;
  o.odom.omega_z_radps = omega_N.z();
  return o;
}

bool bitwise_equal(const ReferenceTrajectory& a, const ReferenceTrajectory& b) {
  if (a.points.size() != b.points.size()) return false;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const ReferencePoint &x = a.points[i], &y = b.points[i];
    if (std::memcmp(x.p_NB_N.data(), y.p_NB_N.data(), sizeof(double) * 3) != 0 ||
        std::memcmp(x.v_NB_N.data(), y.v_NB_N.data(), sizeof(double) * 3) != 0 ||
        std::memcmp(x.q_NB.coeffs().data(), y.q_NB.coeffs().data(), sizeof(double) * 4) != 0)
      return false;
  }
  return true;
}

TEST(ConiOaDynamic, IsCoNiOaBitForBitWhenTheUgvIsAtRest) {
  // v_N = 0 and Omega = 0: v_obs = 0, the cloud does not move, and M (v_init - 0) + 0 is M v_init.
  Rng rng(23, "rest");
  for (const bool paper_form : {false, true})
    for (const VelocityPart part : {VelocityPart::full, VelocityPart::approach}) {
      ConiOaParams p;
      p.paper_form = paper_form;
      DynamicFieldParams dp;
      dp.velocity_part = part;
      for (int k = 0; k < 20; ++k) {
        const Observation obs = observation(Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.5),
                                            pillar_cloud(rng, {rng.uniform(1, 3), rng.uniform(-1, 1)}, 0.3, 800), 0.0,
                                            Eigen::Vector3d::Zero());
        PlannerInput in;
        in.observation = &obs;
        in.goal_N = Eigen::Vector3d(4.0, rng.uniform(-1, 1), 0.5);
        ConiOaPlanner published(p), dynamic(p, true, dp);
        ReferenceTrajectory a, b;
        const PlanSummary sa = published.plan(in, &a), sb = dynamic.plan(in, &b);
        EXPECT_EQ(sa.status, sb.status);
        ASSERT_TRUE(bitwise_equal(a, b)) << "paper_form " << paper_form << ", part " << static_cast<int>(part)
                                         << ", case " << k;
      }
    }
}

TEST(ConiOaDynamic, ApproachVelocityIsThePartOfTheObstacleVelocityTowardsTheUav) {
  // r points from the points towards the UAV: a velocity along +r brings them closer.
  const Eigen::Vector3d r(2.0, 0.0, 0.0);
  EXPECT_TRUE(approach_velocity(r, Eigen::Vector3d(1.5, 0.7, -0.3)).isApprox(Eigen::Vector3d(1.5, 0.0, 0.0), 1e-15));
  EXPECT_EQ(approach_velocity(r, Eigen::Vector3d(-1.5, 0.7, 0.0)), Eigen::Vector3d::Zero());  // receding
  EXPECT_EQ(approach_velocity(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 1.0, 1.0)), Eigen::Vector3d::Zero());
  Rng rng(25, "approach_part");
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d rk(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const Eigen::Vector3d v(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    const Eigen::Vector3d a = approach_velocity(rk, v);
    EXPECT_LT(a.cross(rk).norm(), 1e-12 * (1.0 + rk.norm() * v.norm()));  // along r
    EXPECT_GE(a.dot(rk), 0.0);                                            // never away from the UAV
    EXPECT_NEAR(a.dot(rk), std::max(0.0, v.dot(rk)), 1e-12 * (1.0 + rk.norm() * v.norm()));
  }
}

TEST(ConiOaDynamic, APillarPassingSidewaysMovesTheUavAgainstItOnlyWithTheFullVelocity) {
  // The UGV turns in place at 1.5 rad/s. A pillar 1.5 m beyond the UAV on the same ray from N's
  // origin (|r| about 1, where lambda_t is about 2) passes it at -(Omega x xi), about 4 m/s along
  // -y: across r (which is -x), so it makes no collision. The full form turns the tangential gain lambda_t > 1 onto
  // that velocity and moves the UAV along +y, against the pillar's motion. The approach part is about 0 there, so the
  // UAV stays at its goal as with CoNi-OA.
  Rng rng(26, "sideways");
  const Eigen::Vector3d p_uav(1.0, 0.0, 0.5);
  const Observation obs =
      observation(p_uav, pillar_cloud(rng, {2.75, 0.0}, 0.25, 300), 0.0, Eigen::Vector3d(0.0, 0.0, 1.5));
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = p_uav;
  ConiOaParams p;
  DynamicFieldParams full, approach;
  full.velocity_part = VelocityPart::full;
  approach.velocity_part = VelocityPart::approach;
  approach.predict_cloud_motion = full.predict_cloud_motion = false;  // the pillar stays on the ray
  ConiOaPlanner a(p, true, full), b(p, true, approach);
  ReferenceTrajectory ta, tb;
  a.plan(in, &ta);
  b.plan(in, &tb);
  const Eigen::Vector3d v_a = ta.points.front().v_NB_N, v_b = tb.points.front().v_NB_N;
  EXPECT_GT(v_a.y(), 0.3) << v_a.transpose();
  EXPECT_LT(std::abs(v_a.x()), 0.2 * v_a.y()) << v_a.transpose();
  EXPECT_LT(v_b.norm(), 0.1 * v_a.norm()) << v_b.transpose();
}

TEST(ConiOaDynamic, AtAGoalAtRestItMovesWithAnApproachingPillarWhereCoNiOaStays) {
  // The UGV drives forward at 1.5 m/s; a pillar 0.9 m ahead of the UAV, which holds its goal. In N
  // the pillar comes at 1.5 m/s. CoNi-OA: v_init = 0, so every reference velocity is 0. The dynamic
  // form: the first reference velocity points away from the pillar (-x), at a good part of its speed.
  Rng rng(24, "approach");
  const Eigen::Vector3d p_uav(1.0, 0.8, 0.5);
  const Observation obs = observation(p_uav, pillar_cloud(rng, {2.15, 0.9}, 0.25, 1500), 1.5, Eigen::Vector3d::Zero());
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = p_uav;
  ConiOaParams p;
  p.paper_form = true;
  ConiOaPlanner published(p), dynamic(p, true, DynamicFieldParams{});
  ReferenceTrajectory a, b;
  published.plan(in, &a);
  dynamic.plan(in, &b);
  for (const ReferencePoint& rp : a.points) EXPECT_LT(rp.v_NB_N.norm(), 1e-12);
  EXPECT_LT(b.points.front().v_NB_N.x(), -0.5) << b.points.front().v_NB_N.transpose();
  // Without the cloud's motion over the horizon the pillar stays where the frame saw it.
  DynamicFieldParams frozen;
  frozen.predict_cloud_motion = false;
  ConiOaPlanner still(p, true, frozen);
  ReferenceTrajectory c;
  still.plan(in, &c);
  EXPECT_LT(c.points.front().v_NB_N.x(), 0.0);
  // A speed clip bounds every reference velocity.
  DynamicFieldParams clipped;
  clipped.max_speed_mps = 0.4;
  ConiOaPlanner slow(p, true, clipped);
  ReferenceTrajectory d;
  slow.plan(in, &d);
  for (const ReferencePoint& rp : d.points) EXPECT_LE(rp.v_NB_N.norm(), 0.4 + 1e-12);
}

TEST(ConiOaDynamic, IsCreatedByNameAndFallsBackToARestingUgvBeforeTheFirstOdometry) {
  PlannerConfig config;
  config.type = "coni_oa_dynamic";
  auto planner = make_planner(config);
  EXPECT_STREQ(planner->name(), "coni_oa_dynamic");
  Rng rng(25, "fallback");
  Observation obs = observation(Eigen::Vector3d(1.0, 0.8, 0.5), pillar_cloud(rng, {2.2, 0.9}, 0.25, 800), 1.5,
                                Eigen::Vector3d::Zero());
  obs.odom.valid = false;  // no sample yet: v_N = 0, so CoNi-OA's plan
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = Eigen::Vector3d(3.0, 0.0, 0.5);
  ReferenceTrajectory a, b;
  planner->plan(in, &a);
  ConiOaPlanner(config.params<ConiOaParams>("coni_oa")).plan(in, &b);
  EXPECT_TRUE(bitwise_equal(a, b));
  obs.odom.valid = true;
  obs.odom.v_x_mps = std::nan("");
  EXPECT_EQ(planner->plan(in, &a).status, PlanStatus::invalid_input);
}

}  // namespace
}  // namespace conisim
