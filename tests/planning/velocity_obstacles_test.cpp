#include "conisim/planning/velocity_obstacles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <memory>
#include <vector>

#include "conisim/dynamics/noninertial_model.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/math/rotation.hpp"

namespace conisim {
namespace {

TEST(VelocityObstacles, UnitBallSamplesFillTheBallUniformly) {
  const auto s = unit_ball_samples(2000);
  ASSERT_EQ(s.size(), 2000u);
  EXPECT_EQ(s[0], Eigen::Vector3d::Zero());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int inner = 0;
  for (const auto& x : s) {
    EXPECT_LE(x.norm(), 1.0 + 1e-12);
    mean += x / 2000.0;
    inner += x.norm() < 0.5;
  }
  EXPECT_LT(mean.norm(), 0.02);
  EXPECT_NEAR(inner / 2000.0, 0.125, 0.01);  // volume fraction of the half-radius ball
}

TEST(VelocityObstacles, TrackerEstimatesVelocityAndAccelerationOfAMovingCloud) {
  // A 3 x 3 cloud accelerating along y: x(t) = x0 + (1 t + 0.5 2 t^2) e_y, frames 0.1 s apart.
  PointTracker tr;
  auto frame = [](double t) {
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) pts.emplace_back(2.0f + 0.5f * i, static_cast<float>(0.5 * j + t + t * t), 0.5f);
    return pts;
  };
  PointTracker::Options o;
  o.range_m = 10.0, o.radius_m = 0.3;  // raw differences: filter 1, no clamps
  for (int k = 0; k < 3; ++k) tr.update(frame(0.1 * k), 0.1 * k, Eigen::Vector3d::Zero(), o);
  ASSERT_EQ(tr.tracks().size(), 9u);
  for (const PointTrack& t : tr.tracks()) {
    EXPECT_EQ(t.age, 2);
    // Backward differences at t = 0.2: v = (y(0.2) - y(0.1)) / 0.1 = 1.3 (true 1.4), a = 2.
    EXPECT_NEAR(t.v.y(), 1.3, 1e-4);
    EXPECT_NEAR(t.a.y(), 2.0, 1e-3);
    EXPECT_NEAR(t.v.x(), 0.0, 1e-6);
  }
}

TEST(VelocityObstacles, LpOptimumIsFeasibleAndNoFeasibleSampleIsCloserToTheTarget) {
  Rng rng(3, "lp");
  const auto samples = unit_ball_samples(4000);
  int feasible_cases = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<VelocityHalfSpace> planes;
    const int m = 1 + trial % 6;
    for (int k = 0; k < m; ++k) {
      const Eigen::Vector3d n = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
      planes.push_back({n, n * rng.uniform(-0.8, 0.4)});
    }
    const Eigen::Vector3d centre(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0),
        target(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    for (auto& h : planes) h.q += centre;
    Eigen::Vector3d v;
    const bool ok = solve_velocity_lp(planes, centre, 1.0, target, &v);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : samples) {
      const Eigen::Vector3d x = centre + s;
      bool inside = true;
      for (const auto& h : planes) inside = inside && h.n.dot(x - h.q) >= 0.0;
      if (inside) best = std::min(best, (x - target).norm());
    }
    if (!ok) {
      EXPECT_FALSE(std::isfinite(best)) << "trial " << trial << ": the sampler found a feasible point";
      continue;
    }
    ++feasible_cases;
    EXPECT_LE((v - centre).norm(), 1.0 + 1e-9);
    for (const auto& h : planes) EXPECT_GE(h.n.dot(v - h.q), -1e-9) << "trial " << trial;
    EXPECT_LE((v - target).norm(), best + 1e-9) << "trial " << trial;
  }
  EXPECT_GT(feasible_cases, 100);
}

/// A kinematic loop: the UAV moves exactly along each plan's first step (0.1 s), a point obstacle
/// (a small cluster, as a voxelised LiDAR return) approaches at constant velocity.
struct Encounter {
  double min_distance = std::numeric_limits<double>::infinity();
  double max_accel = 0.0;       // along the executed motion (m/s^2)
  double max_plan_accel = 0.0;  // inside every plan (m/s^2)
  Eigen::Vector3d final_p = Eigen::Vector3d::Zero();
};

Encounter encounter(LocalPlanner& planner, const Eigen::Vector3d& obstacle0, const Eigen::Vector3d& obstacle_v) {
  Observation obs;
  obs.x_hat.p_NB_N = Eigen::Vector3d(0.0, 0.0, 0.5);
  obs.n_hat = inertial_noninertial(9.81);
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = obs.x_hat.p_NB_N;  // hold still: the obstacle must be avoided
  ReferenceTrajectory ref;
  Encounter e;
  for (int k = 0; k <= 60; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector3d o = obstacle0 + obstacle_v * t;
    obs.t_s = t;
    obs.points_time_s = t;
    obs.frame_seq = k + 1;
    obs.points_N.clear();
    for (int dx = -1; dx <= 1; dx += 2)
      for (int dy = -1; dy <= 1; dy += 2)
        obs.points_N.emplace_back((o + Eigen::Vector3d(0.03 * dx, 0.03 * dy, 0.0)).cast<float>());
    e.min_distance = std::min(e.min_distance, (obs.x_hat.p_NB_N - o).head<2>().norm());
    planner.plan(in, &ref);
    Eigen::Vector3d v_prev = obs.x_hat.v_NB_N;
    for (const ReferencePoint& rp : ref.points) {
      e.max_plan_accel = std::max(e.max_plan_accel, (rp.v_NB_N - v_prev).norm() / ref.dt_s);
      v_prev = rp.v_NB_N;
    }
    e.max_accel = std::max(e.max_accel, (ref.points[0].v_NB_N - obs.x_hat.v_NB_N).norm() / ref.dt_s);
    obs.x_hat.p_NB_N = ref.points[0].p_NB_N;
    obs.x_hat.v_NB_N = ref.points[0].v_NB_N;
  }
  e.final_p = obs.x_hat.p_NB_N;
  return e;
}

TEST(VelocityObstacles, VoAndAvoStepAsideFromAPointApproachingAtConstantVelocity) {
  // Along x at 1 m/s from 3 m and along y at 1.5 m/s from 4.5 m, each aimed 0.05 m off the UAV
  // (exactly head-on, AVO's tangent plane can favour running ahead of the obstacle over stepping
  // aside, docs/baselines.md). Success: the UAV's centre stays 0.3 m (sphere 0.2 + 0.1 m
  // clearance) from the point, and it is back near its goal once the point has passed.
  for (const char* name : {"vo", "avo"}) {
    for (const auto& [o0, ov] : {std::pair{Eigen::Vector3d(3.0, 0.05, 0.5), Eigen::Vector3d(-1.0, 0.0, 0.0)},
                                 std::pair{Eigen::Vector3d(0.05, -4.5, 0.5), Eigen::Vector3d(0.0, 1.5, 0.0)}}) {
      ReferenceParams ref;
      std::unique_ptr<LocalPlanner> planner;
      if (std::string(name) == "vo")
        planner = std::make_unique<VoPlanner>(VoParams{}, ref);
      else
        planner = std::make_unique<AvoPlanner>(AvoParams{}, ref);
      const Encounter e = encounter(*planner, o0, ov);
      EXPECT_GT(e.min_distance, 0.3) << name << " obstacle from " << o0.transpose();
      EXPECT_LT(e.final_p.head<2>().norm(), 0.5) << name << ": returns towards the goal after the pass";
    }
  }
}

TEST(VelocityObstacles, AvoNeverExceedsItsAccelerationLimit) {
  AvoParams p;
  AvoPlanner planner(p, ReferenceParams{});
  const Encounter e = encounter(planner, Eigen::Vector3d(3.0, 0.05, 0.5), Eigen::Vector3d(-1.5, 0.0, 0.0));
  // Each step reaches v_new inside the ball |v_new - v| <= delta a_max and relaxes towards it, so
  // the mean acceleration over a step stays below a_max.
  EXPECT_LE(e.max_plan_accel, p.max_accel_mps2 + 1e-9);
  EXPECT_LE(e.max_accel, p.max_accel_mps2 + 1e-9);
  EXPECT_GT(e.max_accel, 0.5);  // it did manoeuvre
}

TEST(VelocityObstacles, EmptyCloudGivesAGoalDirectedReference) {
  for (int which = 0; which < 2; ++which) {
    std::unique_ptr<LocalPlanner> planner;
    if (which == 0)
      planner = std::make_unique<VoPlanner>(VoParams{}, ReferenceParams{});
    else
      planner = std::make_unique<AvoPlanner>(AvoParams{}, ReferenceParams{});
    Observation obs;
    obs.x_hat.p_NB_N = Eigen::Vector3d(0.0, 0.0, 0.5);
    obs.n_hat = inertial_noninertial(9.81);
    obs.frame_seq = 1;
    PlannerInput in;
    in.observation = &obs;
    in.goal_N = Eigen::Vector3d(5.0, 2.0, 1.0);
    ReferenceTrajectory ref;
    const PlanSummary s = planner->plan(in, &ref);
    EXPECT_EQ(s.status, PlanStatus::unmodulated) << planner->name();
    ASSERT_EQ(ref.points.size(), 20u);
    // Planar: the climb takes its share of the reach first, so the path is straight in x-y and
    // every step nearer the goal.
    const Eigen::Vector2d dir = (in.goal_N - obs.x_hat.p_NB_N).head<2>().normalized();
    double prev = (in.goal_N - obs.x_hat.p_NB_N).norm();
    for (const ReferencePoint& rp : ref.points) {
      const Eigen::Vector2d d = (rp.p_NB_N - obs.x_hat.p_NB_N).head<2>();
      EXPECT_LT((rp.p_NB_N - in.goal_N).norm(), prev) << planner->name() << " at t " << rp.t_s;
      EXPECT_LT((d - d.dot(dir) * dir).norm(), 1e-9) << planner->name();
      prev = (rp.p_NB_N - in.goal_N).norm();
    }
  }
}

TEST(VelocityObstacles, NonFiniteStateIsAnInvalidInputStatus) {
  VoPlanner planner(VoParams{}, ReferenceParams{});
  Observation obs;
  obs.x_hat.p_NB_N = Eigen::Vector3d(NAN, 0.0, 0.0);
  PlannerInput in;
  in.observation = &obs;
  ReferenceTrajectory ref;
  EXPECT_EQ(planner.plan(in, &ref).status, PlanStatus::invalid_input);
}

TEST(VelocityObstacles, WithoutObstacleVelocitiesTheFrameIsPlannedAsIfAtRest) {
  // Two frames of a cloud moving at 1 m/s toward the UAV. With obstacle_velocity none the second
  // plan equals that of a fresh planner seeing only the second frame (its tracks have no past,
  // so zero velocity); with filtered estimates it differs (the motion is predicted).
  for (int which = 0; which < 2; ++which) {
    auto make = [&](ObstacleVelocity mode) -> std::unique_ptr<LocalPlanner> {
      if (which == 0) {
        VoParams p;
        p.obstacle_velocity = mode;
        return std::make_unique<VoPlanner>(p, ReferenceParams{});
      }
      AvoParams p;
      p.obstacle_velocity = mode;
      return std::make_unique<AvoPlanner>(p, ReferenceParams{});
    };
    auto frame = [](Observation* obs, double t, int seq) {
      const Eigen::Vector3d o(1.2 - 1.0 * t, 0.1, 0.5);
      obs->t_s = obs->points_time_s = t;
      obs->frame_seq = seq;
      obs->points_N.clear();
      for (int dx = -1; dx <= 1; dx += 2)
        for (int dy = -1; dy <= 1; dy += 2)
          obs->points_N.emplace_back((o + Eigen::Vector3d(0.03 * dx, 0.03 * dy, 0.0)).cast<float>());
    };
    Observation obs;
    obs.x_hat.p_NB_N = Eigen::Vector3d(0.0, 0.0, 0.5);
    obs.n_hat = inertial_noninertial(9.81);
    PlannerInput in;
    in.observation = &obs;
    in.goal_N = obs.x_hat.p_NB_N;
    ReferenceTrajectory none_ref, filtered_ref, fresh_ref;
    auto none = make(ObstacleVelocity::none), filtered = make(ObstacleVelocity::filtered),
         fresh = make(ObstacleVelocity::filtered);
    frame(&obs, 0.0, 1);
    none->plan(in, &none_ref), filtered->plan(in, &filtered_ref);
    frame(&obs, 0.1, 2);
    none->plan(in, &none_ref), filtered->plan(in, &filtered_ref), fresh->plan(in, &fresh_ref);
    ASSERT_EQ(none_ref.points.size(), fresh_ref.points.size());
    double diff_filtered = 0.0;
    for (std::size_t i = 0; i < none_ref.points.size(); ++i) {
      EXPECT_EQ(none_ref.points[i].p_NB_N, fresh_ref.points[i].p_NB_N) << which << " at " << i;
      diff_filtered = std::max(diff_filtered, (filtered_ref.points[i].p_NB_N - fresh_ref.points[i].p_NB_N).norm());
    }
    EXPECT_GT(diff_filtered, 1e-6) << which;
  }
}

/// A rotating, drifting forest of pillars seen from a UAV at a random velocity, frame after frame,
/// planned by two planners that differ only in set_exhaustive: every reference must agree bit for
/// bit (the skipped candidates and obstacles provably could not change a decision).
template <class Planner, class Params> void expect_pruning_changes_no_bit(bool planar, std::uint64_t seed) {
  Rng rng(seed);
  Params params;
  params.planar = planar;
  Planner pruned(params, ReferenceParams{}), exhaustive(params, ReferenceParams{});
  exhaustive.set_exhaustive(true);
  std::vector<Eigen::Vector3d> pillars;
  for (int k = 0; k < 25; ++k) pillars.emplace_back(rng.uniform(-7.0, 7.0), rng.uniform(-7.0, 7.0), 0.0);
  const double omega = rng.uniform(-1.0, 1.0);                                       // the frame's yaw rate (rad/s)
  const Eigen::Vector3d drift(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), 0.0);  // (m/s)
  Observation obs;
  obs.x_hat.p_NB_N = Eigen::Vector3d(0.0, 0.0, 0.5);
  obs.n_hat = inertial_noninertial(9.81);
  PlannerInput in;
  in.observation = &obs;
  ReferenceTrajectory a, b;
  int differing = 0, planned = 0;
  for (int f = 0; f < 30; ++f) {
    const double t = 0.1 * f;
    obs.t_s = obs.points_time_s = t;
    obs.frame_seq = f + 1;
    obs.x_hat.v_NB_N = Eigen::Vector3d(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(-0.3, 0.3));
    in.goal_N = Eigen::Vector3d(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), 0.5);
    const Eigen::AngleAxisd yaw(omega * t, Eigen::Vector3d::UnitZ());
    obs.points_N.clear();
    for (const Eigen::Vector3d& c : pillars)
      for (int k = 0; k < 12; ++k) {
        const double phi = 2.0 * kPi * (k + rng.uniform()) / 12.0;
        const Eigen::Vector3d q =
            yaw * c + drift * t + Eigen::Vector3d(0.15 * std::cos(phi), 0.15 * std::sin(phi), rng.uniform(0.0, 1.5));
        obs.points_N.push_back(q.cast<float>());
      }
    const PlanSummary sa = pruned.plan(in, &a), sb = exhaustive.plan(in, &b);
    ASSERT_EQ(sa.status, sb.status) << "frame " << f;
    ASSERT_EQ(a.points.size(), b.points.size());
    planned += sa.status == PlanStatus::ok;
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      const bool same = a.points[i].p_NB_N == b.points[i].p_NB_N && a.points[i].v_NB_N == b.points[i].v_NB_N &&
                        a.points[i].q_NB.coeffs() == b.points[i].q_NB.coeffs() && a.points[i].u == b.points[i].u;
      differing += same ? 0 : 1;
    }
  }
  EXPECT_EQ(differing, 0) << "seed " << seed << (planar ? " planar" : " 3D");
  EXPECT_GT(planned, 20) << "the obstacles must be near enough to shape the plans";
}

TEST(VelocityObstacles, SkippingCandidatesThatCannotWinChangesNoVoDecision) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed)
    for (bool planar : {true, false}) expect_pruning_changes_no_bit<VoPlanner, VoParams>(planar, seed);
}

/// One obstacle for AVO's half-space tests: relative position 0.2-5 m in a random direction, its
/// velocity and acceleration, and the agent's velocity.
struct AvoObstacle {
  Eigen::Vector3d p_BA, v_B, a_B, v_A;
};
AvoObstacle random_avo_obstacle(Rng& rng) {
  const Eigen::Vector3d dir = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
  const Eigen::Vector3d p_BA = rng.uniform(0.2, 5.0) * dir;
  const Eigen::Vector3d v_B(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1, 1)),
      a_B(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1, 1)),
      v_A(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 1));
  return {p_BA, v_B, a_B, v_A};
}

TEST(VelocityObstacles, RejectingObstaclesBeyondTheDistanceBoundChangesNoAvoDecision) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed)
    for (bool planar : {true, false}) expect_pruning_changes_no_bit<AvoPlanner, AvoParams>(planar, seed);
  // And obstacle by obstacle, over distances where the bound rejects most and where it cannot.
  AvoPlanner pruned(AvoParams{}, ReferenceParams{}), exhaustive(AvoParams{}, ReferenceParams{});
  exhaustive.set_exhaustive(true);
  Rng rng(7);
  int active = 0;
  for (int k = 0; k < 20000; ++k) {
    const auto [p_BA, v_B, a_B, v_A] = random_avo_obstacle(rng);
    VelocityHalfSpace ha{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, hb = ha;
    const bool a = pruned.half_space(p_BA, v_B, a_B, v_A, &ha), b = exhaustive.half_space(p_BA, v_B, a_B, v_A, &hb);
    ASSERT_EQ(a, b) << "case " << k;
    ASSERT_EQ(ha.n, hb.n);
    ASSERT_EQ(ha.q, hb.q);
    active += a;
  }
  EXPECT_GT(active, 1000);   // near obstacles are active ...
  EXPECT_LT(active, 19000);  // ... and far ones are not
}

// AVO's time-sample loop at every vector level against the Eigen expressions it replaced (the
// reference below, as the planner had it), bit for bit, over 20,000 obstacles near and far.
TEST(VelocityObstacles, AvoHalfSpacesAtEveryVectorLevelEqualTheEigenReference) {
  const AvoParams params;
  const double r = params.robot_radius_m + params.obstacle_radius_m, reach = params.delta_s * params.max_accel_mps2;
  auto reference = [&](const Eigen::Vector3d& p_BA, const Eigen::Vector3d& v_B, const Eigen::Vector3d& a_B,
                       const Eigen::Vector3d& v_A, VelocityHalfSpace* h) {
    double best = std::numeric_limits<double>::infinity(), rho_best = 0.0;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k = 1; k <= params.time_samples; ++k) {
      const double t = params.time_horizon_s * k / params.time_samples;
      const double e = 1.0 - std::exp(-t / params.delta_s), kt = t - params.delta_s * e;
      if (kt < 1e-9) continue;
      const Eigen::Vector3d ck = (p_BA + t * v_B + 0.5 * t * t * a_B - params.delta_s * e * v_A) / kt;
      const double rho = r / kt, dist = (v_A - ck).norm() - rho;
      if (dist < best) best = dist, centre = ck, rho_best = rho;
    }
    if (!(best < reach)) return false;
    Eigen::Vector3d n = v_A - centre;
    n = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d(-p_BA.normalized());
    h->n = n;
    h->q = centre + rho_best * n;
    return true;
  };
  for (int l = 0; l <= static_cast<int>(cpu_simd_level()); ++l) {
    AvoPlanner avo(params, ReferenceParams{});
    avo.set_exhaustive(true);  // every obstacle through the sample loop
    avo.set_simd_level(static_cast<SimdLevel>(l));
    Rng rng(11);
    int active = 0;
    for (int k = 0; k < 20000; ++k) {
      const auto [p_BA, v_B, a_B, v_A] = random_avo_obstacle(rng);
      VelocityHalfSpace ha{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, hb = ha;
      const bool a = avo.half_space(p_BA, v_B, a_B, v_A, &ha), b = reference(p_BA, v_B, a_B, v_A, &hb);
      ASSERT_EQ(a, b) << to_string(static_cast<SimdLevel>(l)) << ", case " << k;
      ASSERT_EQ(std::memcmp(ha.n.data(), hb.n.data(), sizeof(double) * 3), 0) << "case " << k;
      ASSERT_EQ(std::memcmp(ha.q.data(), hb.q.data(), sizeof(double) * 3), 0) << "case " << k;
      active += a;
    }
    EXPECT_GT(active, 1000);
    EXPECT_LT(active, 19000);
  }
}

// VO's inner loop at every vector level this CPU runs, against the baseline, bit for bit: random
// neighbours and candidates, with the cases the branches separate (inside the combined radius,
// moving away, grazing, a candidate equal to a neighbour's velocity) and every count 0 .. 67 (the
// vector loops' tails). Then whole plans over rotating forests, planar and 3D.
TEST(VelocityObstacles, EveryVectorLevelGivesTheBaselinesBits) {
  Rng rng(31);
  const TimeToCollisionKernel base = time_to_collision_kernel(SimdLevel::baseline);
  for (int l = 1; l <= static_cast<int>(SimdLevel::avx512); ++l) {
    const auto level = static_cast<SimdLevel>(l);
    if (l > static_cast<int>(cpu_simd_level())) {
      std::cout << "[ SKIPPED  ] " << to_string(level) << ": this CPU cannot run it\n";
      continue;
    }
    const TimeToCollisionKernel f = time_to_collision_kernel(level);
    int finite = 0, zero = 0;
    for (int k = 0; k < 4000; ++k) {
      const int n = k % 68;
      std::vector<float> r[3], v[3];
      for (int j = 0; j < n; ++j)
        for (int d = 0; d < 3; ++d) {
          r[d].push_back(static_cast<float>(rng.uniform(-3.0, 3.0)));
          v[d].push_back(static_cast<float>(rng.uniform(-1.0, 1.0)));
        }
      float c[3];
      for (float& x : c) x = static_cast<float>(rng.uniform(-2.0, 2.0));
      if (n > 0 && k % 7 == 0)  // zero relative velocity with the first neighbour
        for (int d = 0; d < 3; ++d) c[d] = v[d][0];
      const float r2 = static_cast<float>(rng.uniform(0.01, 2.0)), kz = k % 3 == 0 ? 0.0f : 1.0f;
      const float a = base(r[0].data(), r[1].data(), r[2].data(), v[0].data(), v[1].data(), v[2].data(), n, c[0], c[1],
                           c[2], r2, kz);
      const float b =
          f(r[0].data(), r[1].data(), r[2].data(), v[0].data(), v[1].data(), v[2].data(), n, c[0], c[1], c[2], r2, kz);
      ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << to_string(level) << ", case " << k << ": " << a << " vs " << b;
      finite += std::isfinite(a) && a > 0.0f;
      zero += a == 0.0f;
    }
    EXPECT_GT(finite, 500);  // the cases reach every branch
    EXPECT_GT(zero, 100);
  }
  // Whole plans: the planner at the baseline against the planner at the CPU's level.
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    for (bool planar : {true, false}) {
      Rng forest(seed);
      VoParams params;
      params.planar = planar;
      VoPlanner wide(params, ReferenceParams{}), narrow(params, ReferenceParams{});
      wide.set_simd_level(cpu_simd_level());
      narrow.set_simd_level(SimdLevel::baseline);
      Observation obs;
      obs.x_hat.p_NB_N = Eigen::Vector3d(0.0, 0.0, 0.5);
      obs.n_hat = inertial_noninertial(9.81);
      PlannerInput in;
      in.observation = &obs;
      in.goal_N = Eigen::Vector3d(4.0, 1.0, 0.5);
      for (int k = 0; k < 300; ++k)
        obs.points_N.emplace_back(static_cast<float>(forest.uniform(-5.0, 5.0)),
                                  static_cast<float>(forest.uniform(-5.0, 5.0)),
                                  static_cast<float>(forest.uniform(0.0, 1.5)));
      ReferenceTrajectory a, b;
      for (int fr = 0; fr < 10; ++fr) {
        obs.t_s = obs.points_time_s = 0.1 * fr;
        obs.frame_seq = fr + 1;
        obs.x_hat.v_NB_N = Eigen::Vector3d(forest.uniform(-2.0, 2.0), forest.uniform(-2.0, 2.0), 0.0);
        ASSERT_EQ(wide.plan(in, &a).status, narrow.plan(in, &b).status);
        for (std::size_t i = 0; i < a.points.size(); ++i) {
          ASSERT_EQ(a.points[i].p_NB_N, b.points[i].p_NB_N) << "seed " << seed << ", frame " << fr << ", point " << i;
          ASSERT_EQ(a.points[i].v_NB_N, b.points[i].v_NB_N);
        }
      }
    }
}

}  // namespace
}  // namespace conisim
