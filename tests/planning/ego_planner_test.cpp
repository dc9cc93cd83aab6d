#include "conisim/planning/ego_planner.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "conisim/dynamics/noninertial_model.hpp"
#include "conisim/math/rng.hpp"

namespace conisim {
namespace {

EgoPlanner make_planner() { return EgoPlanner(EgoPlannerParams{}, GridMapParams{}, ReferenceParams{}); }

/// Points on a vertical wall segment x = x0, y in [y0, y1] (planar map: the height is immaterial).
void add_wall(std::vector<Eigen::Vector3f>* pts, double x0, double y0, double y1) {
  for (double y = y0; y <= y1 + 1e-9; y += 0.05) pts->emplace_back(static_cast<float>(x0), static_cast<float>(y), 0.5f);
}

double min_distance(const UniformBspline& s, std::span<const Eigen::Vector3f> pts) {
  double best = std::numeric_limits<double>::infinity();
  for (double t = 0.0; t <= s.duration(); t += 0.01) {
    Eigen::Vector3d p;
    s.evaluate(t, &p);
    for (const auto& q : pts) best = std::min(best, (p - q.cast<double>()).head<2>().norm());
  }
  return best;
}

TEST(EgoPlanner, BsplineFitReproducesAQuadraticExactly) {
  // A quadratic lies in the cubic B-spline space: the fit through its samples with its own end
  // derivatives reproduces it everywhere (to 1e-9 m).
  const Eigen::Vector3d a(1.0, -2.0, 0.5), b(0.3, 1.1, -0.2), c(-0.4, 0.25, 0.1);
  auto f = [&](double t) { return Eigen::Vector3d(a + b * t + c * t * t); };
  const double ts = 0.25;
  std::vector<Eigen::Vector3d> samples;
  for (int k = 0; k <= 8; ++k) samples.push_back(f(k * ts));
  const UniformBspline s = UniformBspline::fit(samples, ts, b, 2.0 * c, b + 2.0 * c * 8 * ts, 2.0 * c);
  ASSERT_EQ(s.ctrl.cols(), 11);
  EXPECT_NEAR(s.duration(), 2.0, 1e-12);
  for (double t = 0.0; t <= 2.0; t += 0.037) {
    Eigen::Vector3d p, v, acc;
    s.evaluate(t, &p, &v, &acc);
    EXPECT_LT((p - f(t)).norm(), 1e-9) << t;
    EXPECT_LT((v - (b + 2.0 * c * t)).norm(), 1e-8) << t;
    EXPECT_LT((acc - 2.0 * c).norm(), 1e-7) << t;
  }
}

TEST(EgoPlanner, CollisionPenaltyIsContinuousWithItsDerivativeAtTheJoints) {
  const double sf = 0.5;
  for (double c : {0.0, sf}) {
    double d_lo = 0.0, d_hi = 0.0;
    const double lo = ego_penalty(c - 1e-9, sf, &d_lo), hi = ego_penalty(c + 1e-9, sf, &d_hi);
    EXPECT_NEAR(lo, hi, 1e-8) << c;
    EXPECT_NEAR(d_lo, d_hi, 1e-6) << c;
  }
  for (double c : {-0.3, 0.2, 0.7, 1.5}) {
    double d = 0.0, dp = 0.0, dm = 0.0;
    ego_penalty(c, sf, &d);
    const double fd = (ego_penalty(c + 1e-6, sf, &dp) - ego_penalty(c - 1e-6, sf, &dm)) / 2e-6;
    EXPECT_NEAR(d, fd, 1e-6) << c;
  }
}

TEST(EgoPlanner, CostGradientMatchesCentralDifferences) {
  // Fast, kinked control points (feasibility terms active) with anchors on some of them.
  const EgoPlanner planner = make_planner();
  Rng rng(5, "ego_grad");
  Eigen::Matrix3Xd Q(3, 12);
  for (int i = 0; i < 12; ++i)
    Q.col(i) = Eigen::Vector3d(0.45 * i, rng.uniform(-0.3, 0.3), 0.5 + rng.uniform(-0.2, 0.2));
  std::vector<EgoAnchor> anchors;
  for (int i : {4, 5, 7})
    anchors.push_back({i, Q.col(i) + Eigen::Vector3d(0.1, 0.3, 0.0), Eigen::Vector3d(0.0, -1.0, 0.0)});
  anchors.push_back(
      {5, Q.col(5) - Eigen::Vector3d(0.0, 0.9, 0.0), Eigen::Vector3d(0.0, 1.0, 0.0)});  // beyond s_f: quadratic branch
  const double dt = 0.15;
  Eigen::Matrix3Xd g;
  planner.cost(Q, dt, anchors, &g);
  double worst = 0.0;
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 3; ++k) {
      Eigen::Matrix3Xd qp = Q, qm = Q;
      qp(k, i) += 1e-6, qm(k, i) -= 1e-6;
      const double fd = (planner.cost(qp, dt, anchors, nullptr) - planner.cost(qm, dt, anchors, nullptr)) / 2e-6;
      worst = std::max(worst, std::abs(fd - g(k, i)) / std::max(1.0, std::abs(fd)));
    }
  EXPECT_LT(worst, 1e-5);
}

TEST(EgoPlanner, OptimiserLowersTheCostAndReturnsACollisionFreeSplineAroundAWall) {
  EgoPlanner planner = make_planner();
  std::vector<Eigen::Vector3f> pts;
  add_wall(&pts, 3.0, -1.0, 1.0);
  LocalGridMap map(GridMapParams{});
  map.build(pts, Eigen::Vector3d(0.0, 0.0, 0.5));
  UniformBspline s =
      planner.initial_trajectory(Eigen::Vector3d(0.0, 0.0, 0.5), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                 Eigen::Vector3d(6.0, 0.0, 0.5), Eigen::Vector3d::Zero());
  ASSERT_GE(planner.first_collision(map, s, 0.0), 0.0);  // the straight start crosses the wall
  const EgoReport r = planner.optimize(map, &s);
  EXPECT_EQ(r.outcome, EgoOutcome::ok) << r.message;
  EXPECT_GT(r.anchors, 0);
  EXPECT_GE(r.astar_searches, 1);
  EXPECT_LT(r.cost_final, r.cost_initial);
  EXPECT_LT(planner.first_collision(map, s, 0.0), 0.0);
  // Inflation 0.3 m: the sampled spline keeps its centre 0.25 m (a voxel of slack) from every point.
  EXPECT_GT(min_distance(s, pts), 0.25);
  Eigen::Vector3d p_end;
  s.evaluate(s.duration(), &p_end);
  EXPECT_LT((p_end - Eigen::Vector3d(6.0, 0.0, 0.5)).norm(), 1e-3);  // the end's least-squares fit
}

TEST(EgoPlanner, ReboundFiresWhenTheOptimisedSplineMeetsANewObstacle) {
  // A wall across the straight line (inflated: |y| < 1.3) and two more beyond its ends (inflated:
  // 1.6 < |y| < 2.8). A* passes through a 0.3 m gap; the first optimisation pushes the spline
  // s_f = 0.5 m past the first wall's surface, to |y| ~ 1.8, into the second wall: the re-check
  // finds collisions no anchor explains, and the rebound settles the spline in the gap.
  EgoPlanner planner = make_planner();
  std::vector<Eigen::Vector3f> pts;
  add_wall(&pts, 3.0, -1.0, 1.0);
  add_wall(&pts, 3.0, 1.9, 2.5);
  add_wall(&pts, 3.0, -2.5, -1.9);
  LocalGridMap map(GridMapParams{});
  map.build(pts, Eigen::Vector3d(0.0, 0.0, 0.5));
  UniformBspline s =
      planner.initial_trajectory(Eigen::Vector3d(0.0, 0.0, 0.5), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                 Eigen::Vector3d(6.0, 0.0, 0.5), Eigen::Vector3d::Zero());
  const EgoReport r = planner.optimize(map, &s);
  EXPECT_EQ(r.outcome, EgoOutcome::ok) << r.message;
  EXPECT_GE(r.rebounds, 1);
  EXPECT_GT(r.anchors, 2);
  EXPECT_LT(planner.first_collision(map, s, 0.0), 0.0);
  EXPECT_GT(min_distance(s, pts), 0.25);
  for (int i = 0; i < s.ctrl.cols(); ++i)
    EXPECT_NEAR(s.ctrl(2, i), 0.5, 0.05) << i;  // a planar map gives no reason to climb
}

Observation observation_at(const Eigen::Vector3d& p, double t, std::int64_t seq) {
  Observation obs;
  obs.t_s = t;
  obs.x_hat.p_NB_N = p;
  obs.n_hat = inertial_noninertial(9.81);
  obs.frame_seq = seq;
  obs.points_time_s = t;
  return obs;
}

TEST(EgoPlanner, EmptyCloudGivesAGoalDirectedReference) {
  EgoPlanner planner = make_planner();
  Observation obs = observation_at(Eigen::Vector3d(0.0, 0.0, 0.5), 0.0, 1);
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = Eigen::Vector3d(4.0, 3.0, 1.0);
  ReferenceTrajectory ref;
  EXPECT_EQ(planner.plan(in, &ref).status, PlanStatus::unmodulated);
  ASSERT_EQ(ref.points.size(), 20u);
  const Eigen::Vector3d dir = (in.goal_N - obs.x_hat.p_NB_N).normalized();
  double prev = 0.0;
  for (const ReferencePoint& rp : ref.points) {
    const Eigen::Vector3d d = rp.p_NB_N - obs.x_hat.p_NB_N;
    EXPECT_GT(d.dot(dir), prev);
    EXPECT_LT((d - d.dot(dir) * dir).norm(), 1e-6);  // on the straight line
    EXPECT_LE(rp.v_NB_N.cwiseAbs().maxCoeff(), EgoPlannerParams{}.max_vel_mps * 1.05 + 1e-9);
    prev = d.dot(dir);
  }
}

TEST(EgoPlanner, ANewFrameShowingACollisionAheadTriggersAReplan) {
  EgoPlanner planner = make_planner();
  PlannerInput in;
  in.goal_N = Eigen::Vector3d(6.0, 0.0, 0.5);
  ReferenceTrajectory ref;
  Observation obs = observation_at(Eigen::Vector3d(0.0, 0.0, 0.5), 0.0, 1);
  in.observation = &obs;
  planner.plan(in, &ref);
  EXPECT_EQ(planner.stats().replans, 1);
  // Same trajectory, next control tick, no new frame: no replan.
  obs.t_s = 0.01;
  planner.plan(in, &ref);
  EXPECT_EQ(planner.stats().replans, 1);
  // A wall appears across the plan.
  obs = observation_at(planner.trajectory().ctrl.col(1), 0.1, 2);
  add_wall(&obs.points_N, 3.0, -1.0, 1.0);
  EXPECT_EQ(planner.plan(in, &ref).status, PlanStatus::ok);
  EXPECT_EQ(planner.stats().replans, 2);
  EXPECT_EQ(planner.stats().replans_on_collision, 1);
  EXPECT_LT(planner.first_collision(planner.map(), planner.trajectory(), 0.0), 0.0);
}

TEST(EgoPlanner, EnclosedUavStopsInPlace) {
  // A ring of points around the UAV: A* finds no way out, there is no trajectory to keep, so the
  // reference holds the UAV where it is (emergency stop) and says so.
  EgoPlanner planner = make_planner();
  Observation obs = observation_at(Eigen::Vector3d(0.0, 0.0, 0.5), 0.0, 1);
  for (int k = 0; k < 200; ++k)
    obs.points_N.emplace_back(static_cast<float>(0.9 * std::cos(0.0314159 * k)),
                              static_cast<float>(0.9 * std::sin(0.0314159 * k)), 0.5f);
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = Eigen::Vector3d(5.0, 0.0, 0.5);
  ReferenceTrajectory ref;
  EXPECT_EQ(planner.plan(in, &ref).status, PlanStatus::emergency_stop);
  EXPECT_EQ(planner.stats().emergency_stops, 1);
  for (const ReferencePoint& rp : ref.points) {
    EXPECT_LT((rp.p_NB_N - obs.x_hat.p_NB_N).norm(), 1e-12);
    EXPECT_EQ(rp.v_NB_N, Eigen::Vector3d::Zero());
  }
}

}  // namespace
}  // namespace conisim
